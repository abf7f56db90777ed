"""The at-most-one invariants proved from a domain's actions, and goal equivalence under them."""

from __future__ import annotations

import pytest

from ialp.pddl import Atom, parse_domain, parse_goal, semantics_for
from ialp.pddl.invariants import invariants, mutex_groups
from ialp.pddl.logic import equivalent
from ialp.tasks import get_task

HAND = "at most one of (holding ?o) over all ?o - item"
SUPPORT = "at most one of (on ?o *), (in ?o *), (holding ?o) for each ?o - item"


def test_the_room_keeps_one_support_per_thing_and_one_thing_in_hand(room):
    assert [str(g) for g in mutex_groups(room)] == [HAND, SUPPORT]


@pytest.mark.parametrize(
    ("old", "new", "left"),
    [
        # place forgets to release: held and on the table at once (only in/holding is left,
        # as no action puts a thing in anything)
        ("(on ?obj ?pla) (not (holding ?obj))))\n\n    (:action insert",
         "(on ?obj ?pla)))\n\n    (:action insert",
         [HAND, "at most one of (in ?o *), (holding ?o) for each ?o - item"]),
        # grasp leaves the thing on its support
        ("(forall (?s - locatable) (and (not (on ?obj ?s)) (not (in ?obj ?s))))", "", [HAND]),
        # grasp with something already in hand: two things held
        ("(forall (?y - item) (not (holding ?y))))\n        :effect (and\n            (holding",
         "(and))\n        :effect (and\n            (holding",
         [SUPPORT]),
    ],
)  # fmt: skip
def test_an_action_that_breaks_a_group_leaves_it_unproved(room, old, new, left):
    assert room.text.count(old) == 1
    broken = parse_domain(room.text.replace(old, new))
    assert [str(g) for g in mutex_groups(broken)] == left


def test_every_state_reached_from_the_task_keeps_the_groups():
    """Breadth-first over the take_pillbox task's state space (to depth 6): no state breaks a
    proved group."""
    task = get_task("take_pillbox")
    sem = semantics_for(task.domain, task.objects)
    inv = invariants(task.domain, task.objects)
    assert inv.violations(task.init.atoms) == []
    frontier, seen = [task.init], {task.init}
    for _ in range(6):
        nxt = []
        for state in frontier:
            for _, succ in sem.successors(state):
                if succ not in seen:
                    seen.add(succ)
                    nxt.append(succ)
        frontier = nxt
    assert len(seen) > 200
    assert all(inv.admits(s.atoms) for s in seen)


def test_goals_are_equal_in_the_states_the_invariants_allow(task):
    def g(text):
        return parse_goal(text, task.domain, task.objects)

    inv = invariants(task.domain, task.objects)
    moved = g("(and (on book white_table) (not (on book black_table)))")
    assert not equivalent(moved, g("(on book white_table)"))
    assert equivalent(moved, g("(on book white_table)"), admissible=inv.admits)
    assert not equivalent(
        g("(on book black_table)"), g("(on book white_table)"), admissible=inv.admits
    )
    held = g("(and (holding book) (not (holding pill_box)))")
    assert equivalent(held, g("(holding book)"), admissible=inv.admits)
    assert not equivalent(
        g("(not (on book black_table))"), g("(on book white_table)"), admissible=inv.admits
    )


def test_a_state_with_two_supports_is_named_as_a_violation(task):
    inv = invariants(task.domain, task.objects).holding_in(task.init.atoms)
    assert [str(g) for g in inv.groups] == [HAND, SUPPORT]
    bad = {Atom("on", ("book", "black_table")), Atom("in", ("book", "drawer"))}
    (v,) = inv.violations(bad)
    assert v == f"(in book drawer) and (on book black_table): {SUPPORT}"
    assert not inv.admits(bad)
    # from such a start only the weaker groups can be relied on
    assert [str(g) for g in invariants(task.domain, task.objects).holding_in(bad).groups] == [
        HAND,
        "at most one of (on ?o *), (holding ?o) for each ?o - item",
        "at most one of (in ?o *), (holding ?o) for each ?o - item",
    ]


def test_an_untyped_domain_without_such_actions_has_no_groups():
    d = parse_domain(
        "(define (domain d) (:predicates (p ?x) (q ?x))"
        " (:action a :parameters (?x) :precondition (p ?x) :effect (q ?x)))"
    )
    assert mutex_groups(d) == ()


@pytest.mark.parametrize(
    ("domain", "problem", "kept", "false_at_start"),
    [
        ("blocksworld", "blocksworld-5",
         ["at most one of (on ?o *), (ontable ?o), (holding ?o) for each ?o - object"], True),
        ("gripper", "gripper-4",
         ["at most one of (at-robby ?o) over all ?o - object",
          "at most one of (at ?o *), (carry ?o *) for each ?o - object",
          "at most one of (free ?o), (carry * ?o) for each ?o - object"], True),
        ("briefcase", "briefcase-3", ["at most one of (is-at ?o) over all ?o - location"], False),
    ],
)  # fmt: skip
def test_groups_the_actions_keep_count_only_where_the_initial_state_has_them(
    domain, problem, kept, false_at_start
):
    """Blocksworld's actions keep "at most one block on anything, on the table or held, over
    all blocks" too, but its problems start with many blocks on things: only the groups the
    initial state satisfies are used, and every state reached (depth 8) keeps them."""
    from pathlib import Path

    from ialp.pddl import load_domain, load_problem

    data = Path(__file__).resolve().parent.parent / "data" / "domains"
    d = load_domain(data / f"{domain}-domain.pddl")
    p = load_problem(data / f"{problem}.pddl", d)
    everywhere = invariants(d, p.objects)
    assert bool(everywhere.violations(p.init.atoms)) == false_at_start
    inv = everywhere.holding_in(p.init.atoms)
    assert [str(g) for g in inv.groups] == kept
    sem = semantics_for(d, p.objects)
    frontier, seen = [p.init], {p.init}
    for _ in range(8):
        frontier = [s for st in frontier for _, s in sem.successors(st) if s not in seen]
        seen.update(frontier)
    assert len(seen) > 50 and all(inv.admits(s.atoms) for s in seen)
