;; Negative preconditions: a door must not be locked, a room must not be occupied.
(define (domain negative-preconditions)
  (:requirements :typing :durative-actions :negative-preconditions)
  (:types room)
  (:predicates (locked ?r - room) (occupied ?r - room) (visited ?r - room) (at ?r - room))
  (:durative-action unlock
    :parameters (?r - room)
    :duration (= ?duration 2)
    :condition (at start (locked ?r))
    :effect (at end (not (locked ?r))))
  (:durative-action enter
    :parameters (?from ?to - room)
    :duration (= ?duration 3)
    :condition (and (at start (at ?from)) (at start (not (locked ?to))) (over all (not (occupied ?to))))
    :effect (and (at start (not (at ?from))) (at end (at ?to)) (at end (visited ?to)))))
