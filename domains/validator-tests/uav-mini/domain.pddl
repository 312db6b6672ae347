; A miniature of the surveillance UAV domain of Bernardini, Fox & Long (2017):
; the UAV flies between waypoints and runs search patterns (spirals,
; lawnmowers) that are only worth doing while their target may be there
; (TIL windows) and whose reward changes over time (timed initial fluents).
(define (domain uav-mini)
  (:requirements :typing :durative-actions :numeric-fluents :timed-initial-literals)
  (:types waypoint pattern - object)
  (:predicates (at ?w - waypoint) (active ?p - pattern) (done ?p - pattern)
               (entry ?p - pattern ?w - waypoint) (exit ?p - pattern ?w - waypoint)
               (spiral ?p - pattern) (lawnmower ?p - pattern))
  (:functions (distance ?a ?b - waypoint) (speed) (pattern-time ?p - pattern)
              (rewardof ?p - pattern) (reward))
  (:durative-action fly
    :parameters (?from ?to - waypoint)
    :duration (= ?duration (/ (distance ?from ?to) (speed)))
    :condition (and (at start (at ?from)))
    :effect (and (at start (not (at ?from))) (at end (at ?to))))
  (:durative-action doSpiral
    :parameters (?p - pattern ?in ?out - waypoint)
    :duration (= ?duration (pattern-time ?p))
    :condition (and (at start (at ?in)) (at start (entry ?p ?in)) (at start (exit ?p ?out))
                    (at start (spiral ?p)) (over all (active ?p)))
    :effect (and (at start (not (at ?in))) (at end (at ?out)) (at end (done ?p))
                 (at end (increase (reward) (rewardof ?p)))))
  (:durative-action doLawnmower
    :parameters (?p - pattern ?in ?out - waypoint)
    :duration (= ?duration (pattern-time ?p))
    :condition (and (at start (at ?in)) (at start (entry ?p ?in)) (at start (exit ?p ?out))
                    (at start (lawnmower ?p)) (over all (active ?p)))
    :effect (and (at start (not (at ?in))) (at end (at ?out)) (at end (done ?p))
                 (at end (increase (reward) (rewardof ?p))))))
