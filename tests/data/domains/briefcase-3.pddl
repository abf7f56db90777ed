; Swap the dictionary and the paycheck between home and office, with the briefcase locked
; at the start and a one-way listing of roads (home - park - office) that must be used both ways.
(define (problem briefcase-3)
  (:domain briefcase)
  (:objects home park office - location dictionary paycheck umbrella - portable)
  (:init (is-at office) (locked)
         (road home park) (road park office)
         (at dictionary home) (at paycheck office) (at umbrella park))
  (:goal (and (at dictionary office) (at paycheck home) (is-at home)
              (not (in dictionary)) (not (in paycheck))
              (or (at umbrella home) (at umbrella office)))))
