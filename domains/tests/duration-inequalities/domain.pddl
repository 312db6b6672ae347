;; A flexible wait must stretch until a gate opens (a TIL), and a drill's
;; progress depends on its duration.
(define (domain duration-inequalities)
  (:requirements :durative-actions :fluents :duration-inequalities :timed-initial-literals)
  (:predicates (gate-open) (through) (waited))
  (:functions (depth))
  (:durative-action wait
    :parameters ()
    :duration (and (>= ?duration 1) (<= ?duration 100))
    :condition (at end (gate-open))
    :effect (at end (waited)))
  (:durative-action pass
    :parameters ()
    :duration (= ?duration 2)
    :condition (and (at start (waited)) (at start (gate-open)))
    :effect (at end (through)))
  (:durative-action drill
    :parameters ()
    :duration (and (>= ?duration 2) (<= ?duration 6))
    :condition (at start (>= (depth) 0))
    :effect (at end (increase (depth) ?duration))))
