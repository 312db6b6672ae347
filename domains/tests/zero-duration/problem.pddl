(define (problem zero-duration-1)
  (:domain zero-duration)
  (:init (= (stock) 0))
  (:goal (made)))
