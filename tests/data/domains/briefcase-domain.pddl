; Briefcase world (after Pednault's ADL example), typed, with negative and disjunctive
; preconditions, equality, a universally quantified conditional effect and a lock.
;   * roads are undirected: a move needs a road either way (disjunction);
;   * the briefcase carries everything inside it (forall + when);
;   * a locked briefcase cannot be opened for put-in/take-out (negative preconditions).
(define (domain briefcase)
  (:requirements :strips :typing :negative-preconditions :disjunctive-preconditions
                 :equality :conditional-effects)
  (:types location portable)
  (:predicates (is-at ?l - location) (at ?o - portable ?l - location) (in ?o - portable)
               (road ?a - location ?b - location) (locked))

  (:action move-briefcase
    :parameters (?from - location ?to - location)
    :precondition (and (is-at ?from) (not (= ?from ?to))
                       (or (road ?from ?to) (road ?to ?from)))
    :effect (and (is-at ?to) (not (is-at ?from))
                 (forall (?o - portable)
                   (when (in ?o) (and (at ?o ?to) (not (at ?o ?from)))))))

  (:action put-in
    :parameters (?o - portable ?l - location)
    :precondition (and (at ?o ?l) (is-at ?l) (not (in ?o)) (not (locked)))
    :effect (in ?o))

  (:action take-out
    :parameters (?o - portable)
    :precondition (and (in ?o) (not (locked)))
    :effect (not (in ?o)))

  (:action lock
    :parameters ()
    :precondition (not (locked))
    :effect (locked))

  (:action unlock
    :parameters ()
    :precondition (locked)
    :effect (not (locked))))
