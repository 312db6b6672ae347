(define (problem til-window-1)
  (:domain til-window)
  (:init (ready) (at 10 (visible)) (at 16 (not (visible))))
  (:goal (observed)))
