; PDDL3 hard constraints on a small box-pushing domain (grounder tests).
; The domain's own constraint bounds the moves; the problem adds one of
; every operator, quantified ones, and statically decided ones.
(define (domain boxes)
  (:requirements :strips :typing :negative-preconditions :equality :fluents
                 :disjunctive-preconditions :universal-preconditions :constraints)
  (:types room box)
  (:constants r1 - room)
  (:predicates (at ?b - box ?r - room) (door ?a ?b - room) (heavy ?b - box)
               (marked ?b - box) (ghost ?r - room))
  (:functions (moves) (weight ?b - box))
  (:action push
    :parameters (?b - box ?from ?to - room)
    :precondition (and (at ?b ?from) (door ?from ?to))
    :effect (and (not (at ?b ?from)) (at ?b ?to) (increase (moves) (weight ?b))))
  (:action mark
    :parameters (?b - box)
    :precondition (and (at ?b r1) (heavy ?b))
    :effect (marked ?b))
  (:constraints (always (<= (moves) 10))))
