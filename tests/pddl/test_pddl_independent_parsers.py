"""The room domain and the tasks' problems, read by two independent parsers, and round trips
through ialp's own writer and parser."""

from __future__ import annotations

from pathlib import Path

import pytest
from pddl.formatter import domain_to_string, problem_to_string
from unified_planning.io import PDDLReader
from unified_planning.shortcuts import SequentialSimulator, get_environment

import pddl
from ialp.pddl import (
    Atom,
    Semantics,
    State,
    domain_text,
    parse_domain,
    parse_goal,
    parse_problem,
    write_problem,
)
from ialp.pddl.model import ROOT_TYPE
from ialp.pddl.writer import write_domain

get_environment().credits_stream = None
TASKS = ("insert_book", "lift_bucket", "place_box", "take_jacket", "take_pillbox")
EXTRA_GOALS = (
    "(or (on book bookshelf) (not (holding book)))",
    "(and (not (opened drawer)) (or (at user) (at door)) (holding pill_box))",
    "(forall (?x - portable) (not (holding ?x)))",
)


@pytest.fixture(scope="module")
def files(tmp_path_factory, room, tasks) -> dict[str, Path]:
    """room.pddl and one problem file per task, written by ialp's write_problem."""
    d = tmp_path_factory.mktemp("room")
    out = {"domain": d / "room.pddl"}
    out["domain"].write_text(domain_text("room"), encoding="utf-8")
    for name in TASKS:
        t = tasks[name]
        out[name] = d / f"{name}.pddl"
        out[name].write_text(
            write_problem(room, t.objects, t.init, t.goal, name=name, comment=t.instruction),
            encoding="utf-8",
        )
    return out


def plan_states(sem: Semantics, task) -> list[State]:
    """The states along the task's reference plan (stop excluded), initial state first."""
    states = [task.init]
    for a in task.reference_plan:
        if a.name != "stop":
            states.append(sem.apply(states[-1], a))
    return states


# --- unified-planning -------------------------------------------------------------------------


def up_true_atoms(problem, state) -> set[Atom]:
    """The true ground fluents of a unified-planning state, as ialp atoms."""
    out = set()
    for fluent_exp in problem.initial_values:
        if state.get_value(fluent_exp).bool_constant_value():
            out.add(
                Atom(
                    fluent_exp.fluent().name,
                    tuple(a.object().name for a in fluent_exp.args),
                )
            )
    return out


@pytest.mark.parametrize("name", TASKS)
def test_unified_planning_reads_the_domain_and_each_task(files, room, tasks, name):
    t = tasks[name]
    up = PDDLReader().parse_problem(str(files["domain"]), str(files[name]))
    assert {a.name for a in up.actions} == set(room.actions)
    for a in up.actions:
        assert [p.type.name for p in a.parameters] == [p.type for p in room.actions[a.name].params]
    assert {f.name: len(f.signature) for f in up.fluents} == {
        n: len(ps) for n, ps in room.predicates.items()
    }
    types = {ut.name: (ut.father.name if ut.father else ROOT_TYPE) for ut in up.user_types}
    assert types == room.types
    assert {(o.name, o.type.name) for o in up.all_objects} == {(o.name, o.type) for o in t.objects}
    initial = {
        Atom(k.fluent().name, tuple(a.object().name for a in k.args))
        for k, v in up.initial_values.items()
        if v.bool_constant_value()
    }
    assert initial == set(t.init.atoms)


@pytest.mark.parametrize("name", TASKS)
def test_unified_planning_simulator_agrees_on_the_reference_plan(files, sem, tasks, name):
    """Our Semantics and UP's SequentialSimulator step through the plan in lock-step."""
    t = tasks[name]
    up = PDDLReader().parse_problem(str(files["domain"]), str(files[name]))
    ours = plan_states(sem, t)
    with SequentialSimulator(up) as sim:
        s = sim.get_initial_state()
        assert up_true_atoms(up, s) == set(ours[0].atoms)
        for action, expected in zip(
            [a for a in t.reference_plan if a.name != "stop"], ours[1:], strict=True
        ):
            params = tuple(up.object(a) for a in action.args)
            assert sim.is_applicable(s, up.action(action.name), params), action
            s = sim.apply(s, up.action(action.name), params)
            assert up_true_atoms(up, s) == set(expected.atoms), action
        assert sim.is_goal(s)
        # and UP agrees that the plan was not finished one step earlier
        assert not sim.is_goal(sim.get_initial_state())


# --- the pddl package -------------------------------------------------------------------------


def test_the_pddl_package_reads_the_domain(files, room):
    dd = pddl.parse_domain(files["domain"])
    assert dd.name == room.name
    assert {a.name for a in dd.actions} == set(room.actions)
    assert {p.name: p.arity for p in dd.predicates} == {
        n: len(ps) for n, ps in room.predicates.items()
    }
    assert dict(dd.types) == {t: p for t, p in room.types.items() if p != ROOT_TYPE}
    assert {str(r) for r in dd.requirements} == set(room.requirements)


def test_the_pddl_package_reading_printed_and_read_by_us_is_the_same_domain(files, room):
    """An independent reading of every action, printed by pddl and parsed by ialp, equals ours."""
    back = parse_domain(domain_to_string(pddl.parse_domain(files["domain"])))
    assert back.actions == room.actions
    assert back.predicates == room.predicates
    assert back.types == room.types
    assert set(back.requirements) == set(room.requirements)


@pytest.mark.parametrize("name", TASKS)
def test_the_pddl_package_reads_each_task_problem(files, room, tasks, name):
    t = tasks[name]
    pp = pddl.parse_problem(files[name])
    assert pp.name == name and pp.domain_name == room.name
    assert {(o.name, *o.type_tags) for o in pp.objects} == {(o.name, o.type) for o in t.objects}
    assert {Atom(a.name, tuple(x.name for x in a.terms)) for a in pp.init} == set(t.init.atoms)
    back = parse_problem(problem_to_string(pp), room)
    assert back.goal == t.goal and back.init == t.init and set(back.objects) == set(t.objects)


def test_the_pddl_package_reads_the_domain_as_written_by_write_domain(tmp_path, room):
    path = tmp_path / "written.pddl"
    path.write_text(write_domain(room), encoding="utf-8")
    back = parse_domain(domain_to_string(pddl.parse_domain(path)))
    assert back.actions == room.actions


# --- round trips through ialp's writer and parser ---------------------------------------------


def test_write_problem_round_trips_every_state_of_every_reference_plan(room, sem, tasks):
    n = 0
    for name in TASKS:
        t = tasks[name]
        goals = [t.goal, *(parse_goal(g, room, t.objects) for g in EXTRA_GOALS)]
        for state in plan_states(sem, t):
            for goal in goals:
                text = write_problem(room, t.objects, state, goal, name=name)
                p = parse_problem(text, room, source=f"{name}.pddl")
                assert set(p.objects) == set(t.objects)
                assert p.init == state
                assert p.goal == goal
                assert p.name == name and p.domain_name == room.name
                n += 1
    assert n == sum(len(plan_states(sem, tasks[x])) for x in TASKS) * (1 + len(EXTRA_GOALS))


def test_write_problem_output_is_stable_and_commented(room, task):
    a = write_problem(room, task.objects, task.init, task.goal, comment="line one\nline two")
    b = write_problem(
        room,
        tuple(reversed(task.objects)),
        State.of(reversed(list(task.init))),
        task.goal,
        comment="line one\nline two",
    )
    assert a == b
    assert a.startswith("; line one\n; line two\n(define (problem task)")


def test_write_domain_round_trips_to_an_equivalent_domain(room):
    back = parse_domain(write_domain(room), source="written")
    assert back == room
    assert back.actions == room.actions
    assert back.predicates == room.predicates
    assert back.types == room.types
    assert back.requirements == room.requirements
    assert back.static_predicates == room.static_predicates
    # and a second trip is a fixed point
    assert write_domain(back) == write_domain(room)


def test_write_domain_round_trip_has_the_same_semantics_on_the_tasks_states(room, sem, tasks):
    back = parse_domain(write_domain(room))
    theirs = Semantics(back, sem.objects)  # every task has the same scene
    for name in TASKS:
        t = tasks[name]
        assert set(t.objects) == set(sem.objects)
        frontier = plan_states(sem, t)
        # the plan's states and all their successors
        states = set(frontier) | {s2 for s in frontier for _, s2 in sem.successors(s)}
        for s in states:
            assert theirs.applicable_actions(s) == sem.applicable_actions(s)
            assert theirs.successors(s) == sem.successors(s)


def test_write_domain_with_a_subset_of_actions(room):
    text = write_domain(room, actions=["move", "scan"])
    back = parse_domain(text)
    assert set(back.actions) == {"move", "scan"}
    assert back.actions["move"] == room.actions["move"]
