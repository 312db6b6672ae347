;; A derived predicate (reachability over a network) as a precondition.
(define (domain derived-predicates)
  (:requirements :typing :durative-actions :derived-predicates)
  (:types node)
  (:predicates (link ?a ?b - node) (connected ?a ?b - node) (powered ?n - node) (source ?n - node)
               (switched ?a ?b - node) (can-switch ?a ?b - node))
  (:derived (connected ?a ?b - node)
    (or (switched ?a ?b) (exists (?c - node) (and (switched ?a ?c) (connected ?c ?b)))))
  (:durative-action close-switch
    :parameters (?a ?b - node)
    :duration (= ?duration 2)
    :condition (at start (can-switch ?a ?b))
    :effect (and (at start (not (can-switch ?a ?b))) (at end (switched ?a ?b))))
  (:durative-action power
    :parameters (?s ?n - node)
    :duration (= ?duration 1)
    :condition (and (at start (source ?s)) (over all (connected ?s ?n)))
    :effect (at end (powered ?n))))
