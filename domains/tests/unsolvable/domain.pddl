;; A goal that is unreachable: nothing adds (key).
(define (domain unsolvable)
  (:requirements :durative-actions)
  (:predicates (key) (door-open) (inside))
  (:durative-action open
    :parameters ()
    :duration (= ?duration 1)
    :condition (at start (key))
    :effect (at end (door-open)))
  (:durative-action enter
    :parameters ()
    :duration (= ?duration 1)
    :condition (at start (door-open))
    :effect (at end (inside))))
