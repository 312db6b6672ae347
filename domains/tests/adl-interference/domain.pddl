; Interference through atoms that ADL conditions read without needing them.
; `assemble ?k` reads (stocked ?p) for every part ?p (a quantified
; implication: the parts ?k does not use are still read, by PDDL 2.1's
; no-moving-targets rule as VAL applies it); `inspect ?k` reads (stocked ?p)
; inside a disjunction that its other disjunct makes true; `label ?k` has a
; conditional effect whose condition (at its end) reads (stocked ?p) for
; every part.
; `use ?p` deletes (stocked ?p) at its start and `restock ?p` adds it back at
; its end, so none of them may start at the same time as the three readers.
(define (domain adl-interference)
  (:requirements :typing :adl :durative-actions)
  (:types part kit)
  (:predicates (needs ?k - kit ?p - part) (stocked ?p - part) (fresh ?k - kit)
               (assembled ?k - kit) (inspected ?k - kit) (labelled ?k - kit)
               (used ?p - part) (restocked ?p - part) (complete ?k - kit))
  (:durative-action assemble
    :parameters (?k - kit)
    :duration (= ?duration 2)
    :condition (at start (forall (?p - part) (imply (needs ?k ?p) (stocked ?p))))
    :effect (at end (assembled ?k)))
  (:durative-action inspect
    :parameters (?k - kit)
    :duration (= ?duration 2)
    :condition (at start (or (fresh ?k) (exists (?p - part) (stocked ?p))))
    :effect (at end (inspected ?k)))
  (:durative-action label
    :parameters (?k - kit)
    :duration (= ?duration 2)
    :condition (at start (fresh ?k))
    :effect (and (at end (labelled ?k))
                 (when (at end (forall (?p - part) (stocked ?p))) (at end (complete ?k)))))
  (:durative-action use
    :parameters (?p - part)
    :duration (= ?duration 1)
    :condition (at start (stocked ?p))
    :effect (and (at start (not (stocked ?p))) (at end (used ?p))))
  (:durative-action restock
    :parameters (?p - part)
    :duration (= ?duration 1)
    :condition (at start (used ?p))
    :effect (at end (and (stocked ?p) (restocked ?p)))))
