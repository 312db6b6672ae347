;; Continuous change (#t): the planner rejects it by name (exit 4).
(define (domain continuous-unsupported)
  (:requirements :durative-actions :fluents :continuous-effects)
  (:predicates (filled))
  (:functions (level))
  (:durative-action fill
    :parameters ()
    :duration (= ?duration 10)
    :condition (at start (< (level) 1))
    :effect (and (increase (level) (* #t 0.5)) (at end (filled)))))
