(define (problem unsolvable-deadline-1)
  (:domain unsolvable-deadline)
  (:init (allowed) (at 3 (not (allowed))))
  (:goal (done)))
