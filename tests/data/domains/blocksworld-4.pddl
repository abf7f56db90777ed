; Sussman-like: D C on A, B on table; build the tower A on B on C on D.
(define (problem blocks-4)
  (:domain blocksworld)
  (:objects a b c d)
  (:init (clear c) (clear b) (on c a) (ontable a) (ontable b) (ontable d) (clear d) (handempty))
  (:goal (and (on a b) (on b c) (on c d))))
