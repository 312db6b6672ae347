(define (problem duration-inequalities-1)
  (:domain duration-inequalities)
  (:init (= (depth) 0) (at 30 (gate-open)))
  (:goal (and (through) (>= (depth) 4))))
