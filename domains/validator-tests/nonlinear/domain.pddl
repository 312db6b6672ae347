; Exponential growth: the rate of (x) reads (x). Not supported (exit code 4).
(define (domain vt-nonlinear)
  (:requirements :durative-actions :numeric-fluents :continuous-effects)
  (:functions (x))
  (:durative-action grow
    :parameters ()
    :duration (= ?duration 5)
    :condition (and (over all (>= (x) 0)))
    :effect (and (increase (x) (* #t (x))))))
