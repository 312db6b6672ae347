(define (problem continuous-unsupported-1)
  (:domain continuous-unsupported)
  (:init (= (level) 0))
  (:goal (filled)))
