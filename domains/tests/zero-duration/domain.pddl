;; Durative actions of zero duration (as in the IPC pathways and umts
;; domains): start and end happen at the same instant.
(define (domain zero-duration)
  (:requirements :durative-actions :fluents :negative-preconditions)
  (:predicates (chosen) (made))
  (:functions (stock))
  (:durative-action choose
    :parameters ()
    :duration (= ?duration 0)
    :condition (at start (not (chosen)))
    :effect (at start (chosen)))
  (:durative-action produce
    :parameters ()
    :duration (= ?duration 0)
    :condition (at start (chosen))
    :effect (at end (increase (stock) 1)))
  (:durative-action assemble
    :parameters ()
    :duration (= ?duration 2)
    :condition (at start (>= (stock) 2))
    :effect (and (at start (decrease (stock) 2)) (at end (made)))))
