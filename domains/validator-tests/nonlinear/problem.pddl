(define (problem vt-nonlinear-1)
  (:domain vt-nonlinear)
  (:init (= (x) 1))
  (:goal (and (>= (x) 2))))
