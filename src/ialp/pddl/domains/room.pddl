; The room domain of ialp: mobile manipulation in one room with a TIAGo++ robot.
;
; Based on the IALP paper (AAAI-25), with its errata fixed (see docs/domain.md):
;   * one :predicates section (the paper nests it twice) and a type for every argument;
;   * `place` uses its own parameter (the paper tests `?place`, which is undeclared), requires
;     the receptacle to be placeable, reachable and seen, and releases the object;
;   * `insert` is defined (the paper lists it in a table only);
;   * `lift`, `rotate`, `reach`, `adjust` change the state (the paper leaves them empty);
;   * only the requirements the domain uses are declared.
;
; Predicates. Promptable ones (answered by an LLM/VLM in the closed loop): on, in, holding,
; opened. Grounding ones (computed by perception): at, find, detected, graspable, reachable,
; placeable. In a classical plan the grounding predicates `find`, `graspable` and `placeable`
; describe what perception *will* report once the robot is there; they are never changed by
; an action except `reachable` (by `adjust`) and `at`/`detected` (by moving and scanning).
;
; Semantics chosen where the paper is vague:
;   * `at` means "near". The robot is near one place at a time: moving to X makes it near X,
;     near everything on or in X, near what X stands on or in, and near what it holds; it is no
;     longer near anything else, and what it leaves behind is no longer `detected` (a
;     detection belongs to the current view).
;   * `grasp` lifts a portable object out of its support: afterwards it is no longer `on` or
;     `in` anything. The robot holds at most one object.
;   * A heavy object (the bucket) cannot be put down with `place`; it is `lift`ed onto a
;     surface with both arms: `lift` is "raise the held heavy object and set it on ?pla".
;   * `insert` slides a held portable object into a shelf slot; the object is then `on` the
;     shelf (the instruction says "put it on the bookshelf").
;   * `pull` opens a drawer, `rotate` opens a hinged object (a door, a cabinet) by turning its
;     handle, `push` closes either. Something `in` a closed drawer cannot be detected.
;   * `reach` moves the free arm to touch an object the robot is near and has detected (e.g.
;     to press a button). No predicate records the arm pose, so `reach` changes no state;
;     ialp's feasibility gate rejects such no-ops unless a task asks for them.
;   * `adjust` re-poses the base, torso and head so that a detected object becomes reachable.
;   * "to me" is the goal (and (holding X) (at user)) with `user` of type person; "to the
;     door" is (and (holding X) (at door)).
;   * `alert` (ask a human for help) and `stop` (the task is done) have no preconditions and no
;     effects; ialp's planner gives them their meaning (stop only passes when the goal holds).
(define (domain room)
    (:requirements :strips :typing :negative-preconditions :disjunctive-preconditions
                   :equality :universal-preconditions :conditional-effects)
    (:types
        item furniture openable landmark - locatable
        portable heavy - item          ; portable: one hand; heavy: lifted with both arms
        surface shelf hanger - furniture
        sliding hinged - openable      ; sliding (drawers): pull/push; hinged (doors): rotate/push
        person - landmark
    )
    (:predicates
        (on ?obj - locatable ?base - locatable)   ; ?obj rests on ?base
        (in ?obj - locatable ?container - locatable) ; ?obj is inside ?container
        (holding ?obj - locatable)                 ; a gripper holds ?obj
        (opened ?obj - openable)                   ; ?obj is open
        (at ?obj - locatable)                      ; the robot is near ?obj
        (find ?obj - locatable)                    ; a path to ?obj exists (map + A*)
        (detected ?obj - locatable)                ; ?obj is segmented in the current view
        (graspable ?obj - locatable)               ; grasp candidates on ?obj exist
        (reachable ?obj - locatable)               ; a grasp/place pose on ?obj is reachable
        (placeable ?obj - locatable)               ; a free top surface was found on ?obj
    )

    (:action move ; drive the base to ?to
        :parameters (?to - locatable)
        :precondition (and (find ?to) (not (at ?to)))
        :effect (and
            (at ?to)
            (forall (?x - locatable)
                (and
                    (when (or (on ?x ?to) (in ?x ?to) (on ?to ?x) (in ?to ?x) (holding ?x))
                          (at ?x))
                    (when (and (not (= ?x ?to)) (not (on ?x ?to)) (not (in ?x ?to))
                               (not (on ?to ?x)) (not (in ?to ?x)) (not (holding ?x)))
                          (and (not (at ?x)) (not (detected ?x))))))))

    (:action scan ; look at ?obj with the head camera and segment it
        :parameters (?obj - locatable)
        :precondition (and
            (at ?obj)
            (not (detected ?obj))
            (forall (?d - sliding) (imply (in ?obj ?d) (opened ?d))))
        :effect (detected ?obj))

    (:action grasp ; pick ?obj up with one gripper
        :parameters (?obj - item)
        :precondition (and
            (at ?obj) (detected ?obj) (graspable ?obj) (reachable ?obj)
            (forall (?y - item) (not (holding ?y))))
        :effect (and
            (holding ?obj)
            (forall (?s - locatable) (and (not (on ?obj ?s)) (not (in ?obj ?s))))))

    (:action place ; put the held portable ?obj down on the surface ?pla
        :parameters (?obj - portable ?pla - surface)
        :precondition (and
            (at ?pla) (holding ?obj) (detected ?pla) (placeable ?pla) (reachable ?pla))
        :effect (and (on ?obj ?pla) (not (holding ?obj))))

    (:action insert ; slide the held portable ?obj into a slot of the shelf ?pla
        :parameters (?obj - portable ?pla - shelf)
        :precondition (and
            (at ?pla) (holding ?obj) (detected ?pla) (placeable ?pla) (reachable ?pla))
        :effect (and (on ?obj ?pla) (not (holding ?obj))))

    (:action lift ; raise the held heavy ?obj with both arms and set it on the surface ?pla
        :parameters (?obj - heavy ?pla - surface)
        :precondition (and
            (at ?pla) (holding ?obj) (detected ?pla) (placeable ?pla) (reachable ?pla))
        :effect (and (on ?obj ?pla) (not (holding ?obj))))

    (:action pull ; open the drawer ?obj by its handle
        :parameters (?obj - sliding)
        :precondition (and
            (at ?obj) (detected ?obj) (graspable ?obj) (reachable ?obj) (not (opened ?obj))
            (forall (?y - item) (not (holding ?y))))
        :effect (opened ?obj))

    (:action rotate ; open the hinged ?obj by turning its handle
        :parameters (?obj - hinged)
        :precondition (and
            (at ?obj) (detected ?obj) (graspable ?obj) (reachable ?obj) (not (opened ?obj))
            (forall (?y - item) (not (holding ?y))))
        :effect (opened ?obj))

    (:action push ; close the open ?obj
        :parameters (?obj - openable)
        :precondition (and (at ?obj) (detected ?obj) (reachable ?obj) (opened ?obj))
        :effect (not (opened ?obj)))

    (:action reach ; touch ?obj with the free arm (no state change is modelled)
        :parameters (?obj - locatable)
        :precondition (and (at ?obj) (detected ?obj) (reachable ?obj))
        :effect (and))

    (:action adjust ; re-pose base, torso and head until the detected ?obj is reachable
        :parameters (?obj - locatable)
        :precondition (and (at ?obj) (detected ?obj) (not (reachable ?obj)))
        :effect (reachable ?obj))

    (:action alert ; ask a human for help: the robot cannot go on from what it knows
        :parameters ()
        :precondition (and)
        :effect (and))

    (:action stop ; the task is done
        :parameters ()
        :precondition (and)
        :effect (and))
)
