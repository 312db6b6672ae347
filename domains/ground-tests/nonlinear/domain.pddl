; Non-linear numeric expressions in every place the grounder reads one:
; duration bound, invariant, continuous rate, effect, precondition, metric.
; thrust and isp are static (constants once folded); the rest change.
(define (domain lander)
  (:requirements :typing :durative-actions :fluents :continuous-effects)
  (:types craft)
  (:predicates (ready ?c - craft) (landed ?c - craft))
  (:functions (mass ?c - craft) (thrust ?c - craft) (vel ?c - craft)
              (height ?c - craft) (isp) (burned))
  (:durative-action burn
    :parameters (?c - craft)
    :duration (<= ?duration (/ (height ?c) (* (mass ?c) 0.1)))
    :condition (and (at start (ready ?c)) (over all (> (* (mass ?c) (vel ?c)) 0)))
    :effect (and (increase (vel ?c) (* #t (/ (thrust ?c) (mass ?c))))
                 (at end (decrease (mass ?c) (* ?duration (/ (thrust ?c) (isp)))))
                 (at end (increase (burned) (* ?duration ?duration)))))
  (:action land
    :parameters (?c - craft)
    :precondition (and (ready ?c) (<= (* (vel ?c) (vel ?c)) (* 2 (height ?c))))
    :effect (and (landed ?c)
                 (assign (height ?c) (- (height ?c) (/ (* (vel ?c) (vel ?c)) 2))))))
