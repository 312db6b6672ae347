; A small domain exercising one validator feature per action, for the
; validator's failure fixtures (domains/validator-tests/fixtures/*.plan).
(define (domain vt-rover)
  (:requirements :typing :durative-actions :numeric-fluents :negative-preconditions
                 :equality :conditional-effects :universal-preconditions
                 :existential-preconditions :derived-predicates :duration-inequalities
                 :timed-initial-literals :continuous-effects)
  (:types place item - object)
  (:predicates (at ?p - place) (link ?a ?b - place) (open ?p - place)
               (holding ?i - item) (item-at ?i - item ?p - place) (busy)
               (lit ?p - place) (visible ?p - place) (clean ?p - place) (photo ?p - place))
  (:functions (battery) (cost ?a ?b - place) (weight ?i - item) (load) (capacity)
              (speed) (dist ?a ?b - place) (price ?i - item) (earned))

  ; derived predicate
  (:derived (visible ?p - place) (and (lit ?p) (open ?p)))

  ; at start / over all / numeric precondition / negative precondition / fluent duration
  (:durative-action move
    :parameters (?a ?b - place)
    :duration (= ?duration (/ (dist ?a ?b) (speed)))
    :condition (and (at start (at ?a)) (at start (link ?a ?b)) (over all (open ?b))
                    (at start (>= (battery) (cost ?a ?b))) (at start (not (busy))))
    :effect (and (at start (not (at ?a))) (at end (at ?b))
                 (at start (decrease (battery) (cost ?a ?b)))))

  ; duration inequalities / invariant on the place / numeric capacity
  (:durative-action pick
    :parameters (?i - item ?p - place)
    :duration (and (>= ?duration 1) (<= ?duration 3))
    :condition (and (at start (at ?p)) (at start (item-at ?i ?p)) (over all (at ?p))
                    (at start (<= (+ (load) (weight ?i)) (capacity))))
    :effect (and (at start (not (item-at ?i ?p))) (at start (busy)) (at end (not (busy)))
                 (at end (holding ?i)) (at start (increase (load) (weight ?i)))))

  ; at end condition / conditional effect reading a timed fluent
  (:durative-action drop
    :parameters (?i - item ?p - place)
    :duration (= ?duration 1)
    :condition (and (at start (holding ?i)) (over all (at ?p)) (at end (open ?p)))
    :effect (and (at end (not (holding ?i))) (at end (item-at ?i ?p))
                 (at end (decrease (load) (weight ?i)))
                 (at end (when (clean ?p) (increase (earned) (price ?i))))))

  ; derived-predicate precondition
  (:action photograph
    :parameters (?p - place)
    :precondition (and (at ?p) (visible ?p))
    :effect (photo ?p))

  ; universally quantified precondition
  (:action sweep
    :parameters (?p - place)
    :precondition (and (at ?p) (forall (?i - item) (not (item-at ?i ?p))))
    :effect (clean ?p))

  ; existential precondition and equality
  (:action beam
    :parameters (?a ?b - place)
    :precondition (and (at ?a) (not (= ?a ?b)) (exists (?i - item) (holding ?i)))
    :effect (and (not (at ?a)) (at ?b)))

  ; a numeric precondition on a value set by a timed initial fluent
  (:action sell
    :parameters (?i - item)
    :precondition (and (holding ?i) (>= (price ?i) 15))
    :effect (and (not (holding ?i)) (increase (earned) (price ?i))))

  ; continuous change with a numeric invariant
  (:durative-action drain
    :parameters (?p - place)
    :duration (<= ?duration 100)
    :condition (and (at start (at ?p)) (over all (>= (battery) 0)))
    :effect (and (decrease (battery) (* #t 2))))

  (:durative-action charge
    :parameters (?p - place)
    :duration (<= ?duration 100)
    :condition (and (at start (at ?p)) (over all (at ?p)) (over all (<= (battery) 100)))
    :effect (and (increase (battery) (* #t 2))))
)
