;; A conditional effect whose condition is at start and effect at end.
(define (domain mixed-time)
  (:requirements :durative-actions :conditional-effects)
  (:predicates (p ?x) (q ?x))
  (:durative-action d
    :parameters (?x)
    :duration (= ?duration 1)
    :condition (at start (p ?x))
    :effect (when (at start (p ?x)) (at end (q ?x)))))
