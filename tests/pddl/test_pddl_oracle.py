"""The oracle on the five tasks: optimal plans, optimal next actions, both engines agree."""

from __future__ import annotations

import pytest

from ialp.errors import PlannerError, UnknownNameError
from ialp.pddl import GroundAction, holds
from ialp.pddl.oracle import ENGINES, Oracle

TASKS = ("insert_book", "lift_bucket", "place_box", "take_jacket", "take_pillbox")
OPTIMAL = {"insert_book": 6, "lift_bucket": 7, "place_box": 6, "take_jacket": 4, "take_pillbox": 6}
STOP, ALERT = GroundAction("stop"), GroundAction("alert")


@pytest.fixture(scope="module")
def bfs(room, objects) -> Oracle:
    return Oracle(room, objects)  # every task has the same scene


@pytest.fixture(scope="module")
def fd(room, objects) -> Oracle:
    return Oracle(room, objects, engine="fast-downward")


def replay(oracle: Oracle, state, plan):
    for a in plan:
        state = oracle.semantics.apply(state, a)  # raises if not applicable
    return state


def test_engines_are_named():
    assert ENGINES == ("bfs", "fast-downward")


def test_an_unknown_engine_is_refused(room, objects):
    with pytest.raises(UnknownNameError, match=r"unknown oracle engine 'astar'; accepted: bfs"):
        Oracle(room, objects, engine="astar")


@pytest.mark.parametrize("name", TASKS)
def test_the_reference_plan_is_valid_optimal_and_ends_with_stop(bfs, tasks, name):
    t = tasks[name]
    assert t.reference_plan[-1] == STOP
    steps = t.reference_plan[:-1]
    assert STOP not in steps and ALERT not in steps
    s = t.init
    for i, a in enumerate(steps):
        assert not holds(t.goal, s.atoms), f"goal already holds before step {i}"
        check = bfs.semantics.check(s, a)
        assert check.ok, check.reason()
        nxt = bfs.semantics.apply(s, a)
        assert nxt != s, f"{a} changes nothing"
        s = nxt
    assert holds(t.goal, s.atoms)
    assert len(steps) == OPTIMAL[name] == bfs.distance(t.init, t.goal)


@pytest.mark.parametrize("name", TASKS)
def test_bfs_plans_are_optimal_and_reach_the_goal(bfs, tasks, name):
    t = tasks[name]
    plan = bfs.plan(t.init, t.goal)
    assert plan is not None and plan.engine == "bfs"
    assert len(plan) == OPTIMAL[name]
    assert holds(t.goal, replay(bfs, t.init, plan.actions).atoms)
    assert plan.expanded > len(plan)


@pytest.mark.parametrize("name", TASKS)
def test_bfs_next_actions_along_the_reference_plan(bfs, tasks, name):
    """At every state of the reference plan its next action is optimal and distance drops by 1."""
    t = tasks[name]
    s = t.init
    for i, a in enumerate(t.reference_plan):
        nxt = bfs.optimal_next_actions(s, t.goal)
        assert nxt.distance == OPTIMAL[name] - i
        assert nxt.solvable
        assert a in nxt.actions, (i, sorted(map(str, nxt.actions)))
        if a == STOP:
            assert nxt.actions == {STOP}
            break
        s = bfs.semantics.apply(s, a)


@pytest.mark.parametrize("name", ["place_box", "take_jacket"])
def test_bfs_next_actions_are_exactly_the_successors_one_step_closer(bfs, tasks, name):
    t = tasks[name]
    nxt = bfs.optimal_next_actions(t.init, t.goal)
    d = nxt.distance
    closer = {a for a, s2 in bfs.semantics.successors(t.init) if bfs.distance(s2, t.goal) == d - 1}
    assert nxt.actions == closer
    assert t.reference_plan[0] in closer


def test_optimal_first_actions_include_equivalent_moves(bfs, tasks):
    # moving to the box or to the table it stands on leads to the same state
    t = tasks["place_box"]
    assert bfs.optimal_next_actions(t.init, t.goal).actions == {
        GroundAction("move", ("paper_box",)),
        GroundAction("move", ("wooden_table",)),
    }
    t = tasks["take_pillbox"]
    assert bfs.optimal_next_actions(t.init, t.goal).actions == {GroundAction("move", ("drawer",))}


def test_the_goal_state_gives_stop(bfs, tasks):
    for name in TASKS:
        t = tasks[name]
        goal_state = replay(bfs, t.init, t.reference_plan[:-1])
        nxt = bfs.optimal_next_actions(goal_state, t.goal)
        assert nxt.actions == {STOP} and nxt.distance == 0
        assert bfs.distance(goal_state, t.goal) == 0
        assert len(bfs.plan(goal_state, t.goal)) == 0


def test_an_unsolvable_state_gives_alert(bfs, tasks):
    for name in TASKS:
        t = tasks[name]
        lost = t.init.without(["find"])  # no path to anything
        nxt = bfs.optimal_next_actions(lost, t.goal)
        assert nxt.actions == {ALERT}
        assert nxt.distance is None and not nxt.solvable
        assert bfs.plan(lost, t.goal) is None
        assert bfs.distance(lost, t.goal) is None


def test_next_actions_are_cached(bfs, tasks):
    t = tasks["take_jacket"]
    assert bfs.optimal_next_actions(t.init, t.goal) is bfs.optimal_next_actions(t.init, t.goal)


def test_bfs_gives_up_beyond_max_states(room, objects, tasks):
    t = tasks["lift_bucket"]
    small = Oracle(room, objects, max_states=20)
    with pytest.raises(PlannerError, match=r"gave up after 20 states"):
        small.plan(t.init, t.goal)


# --- Fast Downward ----------------------------------------------------------------------------


@pytest.mark.integration
@pytest.mark.parametrize("name", TASKS)
def test_fast_downward_plans_have_the_optimal_length(fd, bfs, tasks, name):
    t = tasks[name]
    plan = fd.plan(t.init, t.goal)
    assert plan is not None and plan.engine == "fast-downward"
    assert len(plan) == len(bfs.plan(t.init, t.goal)) == OPTIMAL[name]
    assert holds(t.goal, replay(bfs, t.init, plan.actions).atoms)


@pytest.mark.integration
@pytest.mark.parametrize("name", ["insert_book", "take_jacket"])
def test_both_engines_agree_on_the_optimal_next_actions(fd, bfs, tasks, name):
    t = tasks[name]
    a, b = fd.optimal_next_actions(t.init, t.goal), bfs.optimal_next_actions(t.init, t.goal)
    assert a.actions == b.actions
    assert a.distance == b.distance == OPTIMAL[name]
    assert len(a.actions) == 2  # the object or its support: both lead to the same state


@pytest.mark.integration
def test_fast_downward_on_unsolvable_and_goal_states(fd, bfs, tasks):
    t = tasks["take_jacket"]
    lost = t.init.without(["find"])
    nxt = fd.optimal_next_actions(lost, t.goal)  # Fast Downward proves it unsolvable
    assert nxt.actions == {ALERT} and nxt.distance is None
    goal_state = replay(bfs, t.init, t.reference_plan[:-1])
    assert len(fd.plan(goal_state, t.goal)) == 0
    nxt = fd.optimal_next_actions(goal_state, t.goal)
    assert nxt.actions == {STOP} and nxt.distance == 0
