;; Anytime test without :metric (plans improve by makespan): walking takes
;; 10 and is one action; fetching the bike (1) and riding (2) is two actions
;; but ends at 3.001. The first plan walks; the anytime search must ride.
(define (domain anytime-makespan)
  (:requirements :durative-actions)
  (:predicates (home) (away) (bike))
  (:durative-action walk
    :parameters ()
    :duration (= ?duration 10)
    :condition (at start (home))
    :effect (and (at start (not (home))) (at end (away))))
  (:durative-action fetch-bike
    :parameters ()
    :duration (= ?duration 1)
    :condition (at start (home))
    :effect (at end (bike)))
  (:durative-action ride
    :parameters ()
    :duration (= ?duration 2)
    :condition (and (at start (home)) (at start (bike)))
    :effect (and (at start (not (home))) (at end (away)))))
