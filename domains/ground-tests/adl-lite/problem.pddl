;; r3 is behind an implication that never holds (lit r2, r3 unlit).
(define (problem adl-lite-1)
  (:domain adl-lite)
  (:objects r1 r2 r3 - room b1 b2 - ball)
  (:init (at-robby r1) (at b1 r1) (at b2 r1) (free left) (free right)
         (door r1 r2) (door r2 r3) (lit r1) (lit r2) (heavy b1))
  (:goal (and (at b1 r2) (at b2 r2))))
