;; The goal (> (reward) 0) starting from 0: it must be achieved, not assumed.
(define (domain reward-goal)
  (:requirements :durative-actions :fluents :negative-preconditions)
  (:predicates (charged))
  (:functions (reward))
  (:durative-action charge
    :parameters ()
    :duration (= ?duration 2)
    :condition (at start (not (charged)))
    :effect (at end (charged)))
  (:durative-action collect
    :parameters ()
    :duration (= ?duration 3)
    :condition (at start (charged))
    :effect (at end (increase (reward) 1))))
