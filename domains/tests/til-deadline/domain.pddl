;; A delivery must finish before a timed initial literal closes the depot.
(define (domain til-deadline)
  (:requirements :typing :durative-actions :timed-initial-literals)
  (:types parcel)
  (:predicates (depot-open) (loaded ?p - parcel) (delivered ?p - parcel) (waiting ?p - parcel))
  (:durative-action load
    :parameters (?p - parcel)
    :duration (= ?duration 2)
    :condition (and (at start (waiting ?p)) (over all (depot-open)))
    :effect (and (at start (not (waiting ?p))) (at end (loaded ?p))))
  (:durative-action deliver
    :parameters (?p - parcel)
    :duration (= ?duration 3)
    :condition (and (at start (loaded ?p)) (at end (depot-open)))
    :effect (and (at end (not (loaded ?p))) (at end (delivered ?p)))))
