;; p and q depend negatively on each other: no stratification exists.
(define (domain unstratifiable)
  (:requirements :strips :derived-predicates :negative-preconditions)
  (:predicates (p ?x) (q ?x) (r ?x))
  (:derived (p ?x) (and (r ?x) (not (q ?x))))
  (:derived (q ?x) (and (r ?x) (not (p ?x))))
  (:action set :parameters (?x) :precondition (p ?x) :effect (r ?x)))
