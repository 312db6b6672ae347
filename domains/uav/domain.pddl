;; Fixed-wing UAV search domain for search-and-tracking missions (tplan).
;; The model of Bernardini, Fox & Long (2017), Sect. 7.2-7.3 and Appendix:
;; the UAV flies between waypoints and flies search patterns; a pattern
;; takes (timefor ?p) seconds, may only end while its window (active ?p)
;; is open (set by timed initial literals), and adds its current value
;; (rewardof ?p) (set by timed initial fluents) to the accumulated reward.
(define (domain uav)
  (:requirements :typing :durative-actions :fluents :timed-initial-literals
                 :negative-preconditions :equality)
  (:types waypoint pattern - object
          spiral smallLawnmower largeLawnmower patrol - pattern)
  (:predicates
    (at ?w - waypoint)                      ; the UAV is over ?w
    (active ?p - pattern)                   ; ?p's window of opportunity is open
    (beginAt ?w - waypoint ?p - pattern)    ; ?p is entered at ?w
    (endAt ?w - waypoint ?p - pattern))     ; ?p is left at ?w
  (:functions
    (reward)                                ; accumulated expectation of finding the target
    (rewardOf ?p - pattern)                 ; what completing ?p now is worth
    (timeFor ?p - pattern)                  ; seconds to fly ?p
    (distance ?from ?to - waypoint))        ; seconds to fly from ?from to ?to

  (:durative-action fly
    :parameters (?from ?to - waypoint)
    :duration (= ?duration (distance ?from ?to))
    :condition (and (at start (at ?from))
                    (at start (not (= ?from ?to))))
    :effect (and (at start (not (at ?from)))
                 (at end (at ?to))))

  (:durative-action doSpiral
    :parameters (?from ?to - waypoint ?p - spiral)
    :duration (= ?duration (timeFor ?p))
    :condition (and (at start (at ?from))
                    (at start (beginAt ?from ?p))
                    (at start (endAt ?to ?p))
                    (at end (active ?p)))
    :effect (and (at start (not (at ?from)))
                 (at end (at ?to))
                 (at end (increase (reward) (rewardOf ?p)))))

  (:durative-action doSmallLawnmower
    :parameters (?from ?to - waypoint ?p - smallLawnmower)
    :duration (= ?duration (timeFor ?p))
    :condition (and (at start (at ?from))
                    (at start (beginAt ?from ?p))
                    (at start (endAt ?to ?p))
                    (at end (active ?p)))
    :effect (and (at start (not (at ?from)))
                 (at end (at ?to))
                 (at end (increase (reward) (rewardOf ?p)))))

  (:durative-action doLargeLawnmower
    :parameters (?from ?to - waypoint ?p - largeLawnmower)
    :duration (= ?duration (timeFor ?p))
    :condition (and (at start (at ?from))
                    (at start (beginAt ?from ?p))
                    (at start (endAt ?to ?p))
                    (at end (active ?p)))
    :effect (and (at start (not (at ?from)))
                 (at end (at ?to))
                 (at end (increase (reward) (rewardOf ?p)))))

  (:durative-action doPatrol
    :parameters (?from ?to - waypoint ?p - patrol)
    :duration (= ?duration (timeFor ?p))
    :condition (and (at start (at ?from))
                    (at start (beginAt ?from ?p))
                    (at start (endAt ?to ?p))
                    (at end (active ?p)))
    :effect (and (at start (not (at ?from)))
                 (at end (at ?to))
                 (at end (increase (reward) (rewardOf ?p))))))
