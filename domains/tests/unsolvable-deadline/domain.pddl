;; Relaxed-reachable but temporally impossible: the only way to the goal
;; takes longer than the window a timed initial literal leaves.
(define (domain unsolvable-deadline)
  (:requirements :durative-actions :timed-initial-literals)
  (:predicates (allowed) (done))
  (:durative-action work
    :parameters ()
    :duration (= ?duration 5)
    :condition (and (at start (allowed)) (at end (allowed)))
    :effect (at end (done))))
