;; An observation can only run inside a window opened and closed by TILs.
(define (domain til-window)
  (:requirements :durative-actions :timed-initial-literals)
  (:predicates (visible) (observed) (ready) (calibrated))
  (:durative-action calibrate
    :parameters ()
    :duration (= ?duration 4)
    :condition (at start (ready))
    :effect (at end (calibrated)))
  (:durative-action observe
    :parameters ()
    :duration (= ?duration 5)
    :condition (and (at start (calibrated)) (over all (visible)))
    :effect (at end (observed))))
