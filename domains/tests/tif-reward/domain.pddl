;; Timed initial fluents change what finishing a pattern is worth: only a
;; well-timed end earns a reward.
(define (domain tif-reward)
  (:requirements :durative-actions :fluents :timed-initial-literals)
  (:predicates (free) (searched))
  (:functions (reward) (rewardof))
  (:durative-action search
    :parameters ()
    :duration (= ?duration 3)
    :condition (at start (free))
    :effect (and (at start (not (free))) (at end (free)) (at end (searched))
                 (at end (increase (reward) (rewardof))))))
