; `total-cost` has no value in :init; the actions only increase it and the
; metric reads it. VAL applies `increase` to a fluent without a value as if it
; were 0, so plans are valid and valued by their summed costs.
(define (domain metric-uninitialised)
  (:requirements :typing :action-costs)
  (:types place)
  (:predicates (at ?p - place) (road ?a ?b - place))
  (:functions (total-cost) (toll ?a ?b - place))
  (:action drive
    :parameters (?a ?b - place)
    :precondition (and (at ?a) (road ?a ?b))
    :effect (and (not (at ?a)) (at ?b) (increase (total-cost) (toll ?a ?b)))))
