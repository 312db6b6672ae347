;; l5 is only reachable from l4, which nothing reaches: no relaxed solution.
(define (problem trucks-lite-unsolvable)
  (:domain trucks-lite)
  (:objects l1 l2 l3 l4 l5 - location p1 - package t1 t2 - truck)
  (:init (at t1 l1) (pat p1 l1) (road l1 l2) (road l2 l1) (road l4 l5)
         (= (distance l1 l2) 10) (= (distance l2 l1) 10) (= (distance l4 l5) 3)
         (= (fuel t1) 100) (= (fuel t2) 100) (= (fuel-used) 0))
  (:goal (and (pat p1 l2) (pat p1 l5))))
