;; A disjunctive precondition: a bridge can be crossed with a permit or an escort.
(define (domain disjunctive-preconditions)
  (:requirements :durative-actions :disjunctive-preconditions :negative-preconditions)
  (:predicates (permit) (escort) (across) (applied))
  (:durative-action apply
    :parameters ()
    :duration (= ?duration 10)
    :condition (at start (not (applied)))
    :effect (and (at start (applied)) (at end (permit))))
  (:durative-action call-escort
    :parameters ()
    :duration (= ?duration 2)
    :condition (at start (not (escort)))
    :effect (at end (escort)))
  (:durative-action cross
    :parameters ()
    :duration (= ?duration 4)
    :condition (at start (or (permit) (escort)))
    :effect (at end (across))))
