;; Conditional effects at start and at end of durative actions, and in an
;; instantaneous action.
(define (domain conditional-effects)
  (:requirements :typing :durative-actions :conditional-effects :negative-preconditions)
  (:types room)
  (:predicates (light-on ?r - room) (dark ?r - room) (cleaned ?r - room) (inspected ?r - room)
               (has-lamp) (in ?r - room))
  (:action take-lamp
    :parameters ()
    :precondition (not (has-lamp))
    :effect (and (has-lamp) (forall (?r - room) (when (in ?r) (light-on ?r)))))
  (:durative-action clean
    :parameters (?r - room)
    :duration (= ?duration 3)
    :condition (and (at start (in ?r)))
    :effect (and (at start (when (has-lamp) (light-on ?r)))
                 (at end (when (light-on ?r) (cleaned ?r)))))
  (:durative-action inspect
    :parameters (?r - room)
    :duration (= ?duration 1)
    :condition (and (at start (cleaned ?r)) (over all (in ?r)))
    :effect (at end (when (light-on ?r) (inspected ?r)))))
