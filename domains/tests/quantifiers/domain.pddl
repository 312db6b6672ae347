;; Universal and existential preconditions and goals.
(define (domain quantifiers)
  (:requirements :typing :durative-actions :universal-preconditions :existential-preconditions)
  (:types box truck)
  (:predicates (packed ?b - box) (sealed ?t - truck) (in ?b - box ?t - truck) (ready ?t - truck))
  (:durative-action pack
    :parameters (?b - box ?t - truck)
    :duration (= ?duration 2)
    :condition (at start (ready ?t))
    :effect (and (at end (packed ?b)) (at end (in ?b ?t))))
  (:durative-action seal
    :parameters (?t - truck)
    :duration (= ?duration 1)
    :condition (and (at start (forall (?b - box) (packed ?b)))
                    (at start (exists (?b - box) (in ?b ?t))))
    :effect (at end (sealed ?t))))
