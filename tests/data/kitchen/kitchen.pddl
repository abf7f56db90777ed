; A small domain written outside ialp, with predicate names of its own (tests: a user's
; domain runs; with kitchen.roles.toml beside it, the symbolic world senses what it declares).
(define (domain kitchen)
  (:requirements :strips :typing :negative-preconditions)
  (:types dish station - object)
  (:predicates
    (near ?s - station)
    (route ?s - station)
    (seen ?d - dish)
    (carrying ?d - dish)
    (dirty ?d - dish)
    (sits ?d - dish ?s - station))
  (:action walk
    :parameters (?s - station)
    :precondition (and (route ?s) (not (near ?s)))
    :effect (near ?s))
  (:action look
    :parameters (?d - dish ?s - station)
    :precondition (and (near ?s) (sits ?d ?s) (not (seen ?d)))
    :effect (seen ?d))
  (:action take
    :parameters (?d - dish ?s - station)
    :precondition (and (near ?s) (seen ?d) (sits ?d ?s) (not (carrying ?d)))
    :effect (and (carrying ?d) (not (sits ?d ?s))))
  (:action scrub
    :parameters (?d - dish ?s - station)
    :precondition (and (carrying ?d) (near ?s) (dirty ?d))
    :effect (not (dirty ?d)))
  (:action alert :parameters () :precondition (and) :effect (and))
  (:action stop :parameters () :precondition (and) :effect (and)))
