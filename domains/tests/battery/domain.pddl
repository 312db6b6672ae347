;; A rover whose moves drain a battery it must recharge.
(define (domain battery)
  (:requirements :typing :durative-actions :fluents)
  (:types loc)
  (:predicates (at ?l - loc) (link ?a ?b - loc) (station ?l - loc))
  (:functions (battery) (capacity) (cost ?a ?b - loc))
  (:durative-action move
    :parameters (?a ?b - loc)
    :duration (= ?duration 2)
    :condition (and (at start (at ?a)) (at start (link ?a ?b))
                    (at start (>= (battery) (cost ?a ?b))))
    :effect (and (at start (not (at ?a))) (at end (at ?b))
                 (at start (decrease (battery) (cost ?a ?b)))))
  (:durative-action recharge
    :parameters (?l - loc)
    :duration (= ?duration 5)
    :condition (and (over all (at ?l)) (at start (station ?l)) (at start (< (battery) (capacity))))
    :effect (at end (assign (battery) (capacity)))))
