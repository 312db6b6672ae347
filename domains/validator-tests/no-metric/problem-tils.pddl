; Three timed initial literals, two of them at one time, all after the plan: without a
; :metric VAL values a plan at its number of steps plus one per timed literal (8 here).
(define (problem no-metric-tils)
  (:domain adl-interference)
  (:objects bolt nut - part box - kit)
  (:init (needs box bolt) (stocked bolt) (stocked nut) (fresh box)
         (at 100 (needs box nut)) (at 100 (fresh box)) (at 200 (needs box bolt)))
  (:goal (and (assembled box) (inspected box) (labelled box) (used nut) (restocked nut))))
