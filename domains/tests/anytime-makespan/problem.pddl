(define (problem anytime-makespan-1)
  (:domain anytime-makespan)
  (:init (home))
  (:goal (away)))
