(define (problem unsolvable-1)
  (:domain unsolvable)
  (:init)
  (:goal (inside)))
