; A courier on a ring of four places, with PDDL3 hard constraints in the
; problems (tests of the planner's constraint compilation).
(define (domain courier)
  (:requirements :strips :typing :negative-preconditions :durative-actions :constraints)
  (:types place parcel)
  (:predicates (at ?p - place) (road ?a ?b - place)
               (parcel-at ?x - parcel ?p - place) (carrying ?x - parcel))
  (:durative-action drive
    :parameters (?a ?b - place)
    :duration (= ?duration 2)
    :condition (and (at start (at ?a)) (at start (road ?a ?b)))
    :effect (and (at start (not (at ?a))) (at end (at ?b))))
  (:durative-action pick
    :parameters (?x - parcel ?p - place)
    :duration (= ?duration 1)
    :condition (and (over all (at ?p)) (at start (parcel-at ?x ?p)))
    :effect (and (at start (not (parcel-at ?x ?p))) (at end (carrying ?x))))
  (:durative-action drop
    :parameters (?x - parcel ?p - place)
    :duration (= ?duration 1)
    :condition (and (over all (at ?p)) (at start (carrying ?x)))
    :effect (and (at start (not (carrying ?x))) (at end (parcel-at ?x ?p)))))
