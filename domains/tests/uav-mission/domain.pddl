;; A small UAV search mission in the style of Bernardini, Fox & Long (2017):
;; fly between waypoints, fly search patterns inside their windows (TILs),
;; earn the pattern's current value (TIFs) when it ends.
(define (domain uav-mission)
  (:requirements :typing :durative-actions :fluents :timed-initial-literals :negative-preconditions :equality)
  (:types waypoint pattern - object)
  (:predicates (at ?w - waypoint) (active ?p - pattern) (beginat ?w - waypoint ?p - pattern)
               (endat ?w - waypoint ?p - pattern) (done ?p - pattern))
  (:functions (reward) (rewardof ?p - pattern) (timefor ?p - pattern) (distance ?a ?b - waypoint))
  (:durative-action fly
    :parameters (?from ?to - waypoint)
    :duration (= ?duration (distance ?from ?to))
    :condition (and (at start (at ?from)) (at start (not (= ?from ?to))))
    :effect (and (at start (not (at ?from))) (at end (at ?to))))
  (:durative-action dopattern
    :parameters (?from ?to - waypoint ?p - pattern)
    :duration (= ?duration (timefor ?p))
    :condition (and (at start (at ?from)) (at start (beginat ?from ?p)) (at start (endat ?to ?p))
                    (at start (not (done ?p))) (at end (active ?p)))
    :effect (and (at start (not (at ?from))) (at end (at ?to)) (at end (done ?p))
                 (at end (increase (reward) (rewardof ?p))))))
