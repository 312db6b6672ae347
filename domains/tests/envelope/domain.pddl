;; Required concurrency: an envelope action `operate` must contain take-off,
;; fly and land, and its duration is bounded by the flight time.
(define (domain envelope)
  (:requirements :typing :durative-actions :fluents :duration-inequalities)
  (:types place)
  (:predicates (operating) (airborne) (landed) (at ?p - place) (done))
  (:functions (maxflighttime) (dist ?a ?b - place))
  (:durative-action operate
    :parameters ()
    :duration (<= ?duration (maxflighttime))
    :condition (and (at start (landed)) (at end (landed)))
    :effect (and (at start (operating)) (at end (not (operating))) (at end (done))))
  (:durative-action takeoff
    :parameters ()
    :duration (= ?duration 1)
    :condition (and (at start (landed)) (over all (operating)))
    :effect (and (at start (not (landed))) (at end (airborne))))
  (:durative-action fly
    :parameters (?a ?b - place)
    :duration (= ?duration (dist ?a ?b))
    :condition (and (at start (at ?a)) (over all (airborne)) (over all (operating)))
    :effect (and (at start (not (at ?a))) (at end (at ?b))))
  (:durative-action land
    :parameters ()
    :duration (= ?duration 1)
    :condition (and (at start (airborne)) (over all (operating)))
    :effect (and (at start (not (airborne))) (at end (landed)))))
