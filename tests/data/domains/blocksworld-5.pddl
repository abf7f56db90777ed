; Five blocks: reverse the tower e-d-c-b-a (a on top) into a on table ... e on top.
(define (problem blocks-5)
  (:domain blocksworld)
  (:objects a b c d e)
  (:init (handempty) (ontable e) (on d e) (on c d) (on b c) (on a b) (clear a))
  (:goal (and (on e d) (on d c) (on c b) (on b a))))
