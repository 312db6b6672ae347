;; Gripper-like ADL domain (grounder tests): disjunction, implication,
;; equality with constants, existential precondition, universal conditional effects.
(define (domain adl-lite)
  (:requirements :adl)
  (:types room ball gripper)
  (:constants left right - gripper)
  (:predicates (at-robby ?r - room) (at ?b - ball ?r - room) (free ?g - gripper)
               (carry ?b - ball ?g - gripper) (door ?a ?b - room) (lit ?r - room)
               (heavy ?b - ball))
  (:action move
    :parameters (?from ?to - room)
    :precondition (and (at-robby ?from) (not (= ?from ?to))
                       (or (door ?from ?to) (door ?to ?from))
                       (imply (lit ?from) (lit ?to)))
    :effect (and (at-robby ?to) (not (at-robby ?from))))
  (:action pick
    :parameters (?b - ball ?r - room ?g - gripper)
    :precondition (and (at ?b ?r) (at-robby ?r) (free ?g)
                       (or (not (heavy ?b)) (= ?g left)))
    :effect (and (carry ?b ?g) (not (at ?b ?r)) (not (free ?g))))
  (:action drop
    :parameters (?b - ball ?r - room ?g - gripper)
    :precondition (and (carry ?b ?g) (at-robby ?r))
    :effect (and (at ?b ?r) (free ?g) (not (carry ?b ?g))))
  (:action drop-all
    :parameters (?r - room)
    :precondition (and (at-robby ?r) (exists (?b - ball ?g - gripper) (carry ?b ?g)))
    :effect (forall (?b - ball ?g - gripper)
              (when (carry ?b ?g) (and (at ?b ?r) (free ?g) (not (carry ?b ?g)))))))
