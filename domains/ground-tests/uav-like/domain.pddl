;; A UAV-like search domain (grounder tests): fly between waypoints, fly a
;; pattern whose duration is (timefor ?p), while its window (active ?p) is
;; open (TILs), earning its current (rewardof ?p) (set by TIFs).
(define (domain uav-like)
  (:requirements :typing :durative-actions :fluents :timed-initial-literals :equality)
  (:types waypoint pattern - object)
  (:predicates (at ?w - waypoint) (active ?p - pattern)
               (beginAt ?w - waypoint ?p - pattern) (endAt ?w - waypoint ?p - pattern))
  (:functions (reward) (rewardof ?p - pattern) (timefor ?p - pattern)
              (distance ?from ?to - waypoint))
  (:durative-action fly
    :parameters (?from ?to - waypoint)
    :duration (= ?duration (distance ?from ?to))
    :condition (and (at start (at ?from)) (at start (not (= ?from ?to))))
    :effect (and (at start (not (at ?from))) (at end (at ?to))))
  (:durative-action doSpiral
    :parameters (?from ?to - waypoint ?p - pattern)
    :duration (= ?duration (timefor ?p))
    :condition (and (at start (at ?from)) (at start (beginAt ?from ?p))
                    (at start (endAt ?to ?p)) (at end (active ?p)))
    :effect (and (at start (not (at ?from))) (at end (at ?to))
                 (at end (increase (reward) (rewardof ?p))))))
