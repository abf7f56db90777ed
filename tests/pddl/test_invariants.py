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
    inv = invariants(task.domain, task.objects)
    bad = {Atom("on", ("book", "black_table")), Atom("in", ("book", "drawer"))}
    (v,) = inv.violations(bad)
    assert "(in book drawer) and (on book black_table)" in v and "for each ?o - item" in v
    assert not inv.admits(bad)
    assert inv.holding_in(bad).groups == inv.groups[:1]  # only "one thing in hand" is left


def test_an_untyped_domain_without_such_actions_has_no_groups():
    d = parse_domain(
        "(define (domain d) (:predicates (p ?x) (q ?x))"
        " (:action a :parameters (?x) :precondition (p ?x) :effect (q ?x)))"
    )
    assert mutex_groups(d) == ()
