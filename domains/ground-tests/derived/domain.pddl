;; Derived predicates in two strata (grounder tests).
(define (domain derived-lite)
  (:requirements :strips :typing :derived-predicates :negative-preconditions)
  (:types node)
  (:predicates (edge ?a ?b - node) (reach ?a - node) (unsafe ?a - node)
               (blocked ?a - node) (at ?a - node) (visited ?a - node))
  (:derived (reach ?b - node)
    (or (at ?b) (exists (?a - node) (and (reach ?a) (edge ?a ?b) (not (blocked ?b))))))
  (:derived (unsafe ?a - node) (not (reach ?a)))
  (:action go
    :parameters (?a ?b - node)
    :precondition (and (at ?a) (reach ?b) (not (unsafe ?b)))
    :effect (and (not (at ?a)) (at ?b) (visited ?b)))
  (:action block
    :parameters (?a - node)
    :precondition (not (blocked ?a))
    :effect (blocked ?a)))
