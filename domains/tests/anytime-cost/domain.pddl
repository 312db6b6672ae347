;; Anytime test: three routes from a to d. The direct hop is one step but
;; costs 10; via b costs 5 (two steps); via b and c costs 2 (three steps).
;; A step-counting heuristic finds the direct hop first; the anytime search
;; must then find the cheaper routes, each plan strictly cheaper.
(define (domain anytime-cost)
  (:requirements :typing :durative-actions :fluents)
  (:types place)
  (:predicates (at ?p - place) (link ?from ?to - place))
  (:functions (total-cost) (price ?from ?to - place))
  (:durative-action hop
    :parameters (?from ?to - place)
    :duration (= ?duration 1)
    :condition (and (at start (at ?from)) (at start (link ?from ?to)))
    :effect (and (at start (not (at ?from)))
                 (at end (at ?to))
                 (at end (increase (total-cost) (price ?from ?to))))))
