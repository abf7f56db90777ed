"""Standard planning domains beyond the room: blocksworld, gripper and an ADL briefcase world.

Each is read by ialp and by unified-planning; the oracle plans it with both engines; the plan
is replayed step by step with ialp's Semantics and with unified-planning's SequentialSimulator,
and the true ground fluents are compared after every step.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from unified_planning.io import PDDLReader
from unified_planning.shortcuts import SequentialSimulator, get_environment

import pddl
from ialp.pddl import (
    Atom,
    GroundAction,
    Or,
    Semantics,
    TypedObject,
    holds,
    load_domain,
    load_problem,
    parse_domain,
    parse_problem,
    write_problem,
)
from ialp.pddl.oracle import Oracle
from ialp.pddl.writer import write_domain

get_environment().credits_stream = None
DATA = Path(__file__).resolve().parent.parent / "data" / "domains"
PROBLEMS = {  # problem -> (domain, optimal plan length)
    "blocksworld-4": ("blocksworld", 6),
    "blocksworld-5": ("blocksworld", 10),
    "gripper-4": ("gripper", 11),
    "briefcase-3": ("briefcase", 12),
}


def files(problem: str) -> tuple[Path, Path]:
    return DATA / f"{PROBLEMS[problem][0]}-domain.pddl", DATA / f"{problem}.pddl"


def load(problem: str):
    dom, prob = files(problem)
    d = load_domain(dom)
    return d, load_problem(prob, d)


def read_up(problem: str):
    dom, prob = files(problem)
    return PDDLReader().parse_problem(str(dom), str(prob))


def up_true_atoms(up, state) -> set[Atom]:
    return {
        Atom(f.fluent().name, tuple(a.object().name for a in f.args))
        for f in up.initial_values
        if state.get_value(f).bool_constant_value()
    }


def up_applicable(sim, state) -> set[GroundAction]:
    return {
        GroundAction(a.name, tuple(p.object().name for p in params))
        for a, params in sim.get_applicable_actions(state)
    }


@pytest.fixture(scope="module")
def bfs_plans():
    out = {}
    for name in PROBLEMS:
        d, p = load(name)
        out[name] = Oracle(d, p.objects).plan(p.init, p.goal)
    return out


@pytest.mark.parametrize("name", PROBLEMS)
def test_both_parsers_read_the_same_problem(name):
    d, p = load(name)
    up = read_up(name)
    assert {a.name for a in up.actions} == set(d.actions)
    for a in up.actions:
        assert len(a.parameters) == d.actions[a.name].arity
    assert {f.name: len(f.signature) for f in up.fluents} == {
        n: len(ps) for n, ps in d.predicates.items()
    }
    assert {o.name for o in up.all_objects} == {o.name for o in p.objects}
    initial = {
        Atom(k.fluent().name, tuple(a.object().name for a in k.args))
        for k, v in up.initial_values.items()
        if v.bool_constant_value()
    }
    assert initial == set(p.init.atoms)


@pytest.mark.parametrize("name", PROBLEMS)
def test_the_pddl_package_reads_the_files_too(name):
    dom, prob = files(name)
    d, p = load(name)
    dd = pddl.parse_domain(dom)
    assert {a.name for a in dd.actions} == set(d.actions)
    if name == "briefcase-3":
        # pddl parses a problem without its domain's requirements, so it refuses the (or ...)
        # in this goal whatever the files say: a limitation of that package
        return
    pp = pddl.parse_problem(prob)
    assert {o.name for o in pp.objects} == {o.name for o in p.objects}


def test_the_briefcase_domain_uses_negation_disjunction_and_conditional_effects():
    d, p = load("briefcase-3")
    move = d.actions["move-briefcase"]
    assert any(isinstance(x, Or) for x in move.precondition.args)
    assert ":conditional-effects" in d.requirements
    assert isinstance(p.goal.args[-1], Or)
    assert d.static_predicates == {"road"}


@pytest.mark.parametrize("name", PROBLEMS)
def test_bfs_plan_has_the_optimal_length_and_reaches_the_goal(bfs_plans, name):
    d, p = load(name)
    plan = bfs_plans[name]
    assert plan is not None and len(plan) == PROBLEMS[name][1]
    sem = Semantics(d, p.objects)
    s = p.init
    for a in plan.actions:
        s = sem.apply(s, a)
    assert holds(p.goal, s.atoms)


@pytest.mark.parametrize("name", PROBLEMS)
def test_the_plan_replays_identically_in_unified_plannings_simulator(bfs_plans, name):
    d, p = load(name)
    sem = Semantics(d, p.objects)
    up = read_up(name)
    with SequentialSimulator(up) as sim:
        ups = sim.get_initial_state()
        ours = p.init
        assert up_true_atoms(up, ups) == set(ours.atoms)
        assert not sim.is_goal(ups)
        for a in bfs_plans[name].actions:
            assert up_applicable(sim, ups) == set(sem.applicable_actions(ours)), a
            ours = sem.apply(ours, a)
            ups = sim.apply(ups, up.action(a.name), tuple(up.object(x) for x in a.args))
            assert up_true_atoms(up, ups) == set(ours.atoms), a
        assert sim.is_goal(ups)
        assert holds(p.goal, ours.atoms)


@pytest.mark.parametrize("name", ["briefcase-3", "blocksworld-4"])
def test_next_actions_match_the_simulator_on_the_whole_optimal_frontier(name):
    """Every optimal first action, applied by both, yields the same state."""
    d, p = load(name)
    oracle = Oracle(d, p.objects)
    up = read_up(name)
    first = oracle.optimal_next_actions(p.init, p.goal)
    assert first.distance == PROBLEMS[name][1]
    with SequentialSimulator(up) as sim:
        s0 = sim.get_initial_state()
        for a in first.actions:
            ups = sim.apply(s0, up.action(a.name), tuple(up.object(x) for x in a.args))
            assert up_true_atoms(up, ups) == set(oracle.semantics.apply(p.init, a).atoms)


@pytest.mark.parametrize("name", PROBLEMS)
def test_write_domain_round_trips(name):
    d, p = load(name)
    back = parse_domain(write_domain(d))
    assert back == d
    again = parse_problem(write_problem(d, p.objects, p.init, p.goal), back)
    assert again.init == p.init and again.goal == p.goal and set(again.objects) == set(p.objects)


@pytest.mark.parametrize("name", ["blocksworld-4", "gripper-4"])
def test_write_domain_of_an_untyped_domain_is_valid_pddl(tmp_path, name):
    d, _ = load(name)
    path = tmp_path / "written.pddl"
    path.write_text(write_domain(d), encoding="utf-8")
    pddl.parse_domain(path)


@pytest.mark.integration
@pytest.mark.parametrize("name", PROBLEMS)
def test_fast_downward_agrees_and_its_plan_replays_in_both_simulators(bfs_plans, name):
    d, p = load(name)
    plan = Oracle(d, p.objects, engine="fast-downward").plan(p.init, p.goal)
    assert plan is not None
    assert len(plan) == len(bfs_plans[name]) == PROBLEMS[name][1]
    sem = Semantics(d, p.objects)
    up = read_up(name)
    with SequentialSimulator(up) as sim:
        ups, ours = sim.get_initial_state(), p.init
        for a in plan.actions:
            ours = sem.apply(ours, a)
            ups = sim.apply(ups, up.action(a.name), tuple(up.object(x) for x in a.args))
            assert up_true_atoms(up, ups) == set(ours.atoms), a
        assert sim.is_goal(ups) and holds(p.goal, ours.atoms)


def briefcase_with_a_constant():
    """The briefcase world with ``home`` a domain constant instead of a problem object."""
    dom, prob = files("briefcase-3")
    text = dom.read_text().replace("(:predicates", "(:constants home - location)\n  (:predicates")
    d = parse_domain(text, source="briefcase+constant")
    p = parse_problem(
        prob.read_text().replace("home park office - location", "park office - location"), d
    )
    return d, p


def test_domain_constants_are_objects_of_the_semantics_and_survive_the_writer():
    d, p = briefcase_with_a_constant()
    assert d.constants == (TypedObject("home", "location"),)
    assert "home" not in {o.name for o in p.objects}
    assert Atom("at", ("dictionary", "home")) in p.init
    assert parse_domain(write_domain(d)) == d
    plan = Oracle(d, p.objects).plan(p.init, p.goal)
    assert len(plan) == PROBLEMS["briefcase-3"][1]


@pytest.mark.integration
def test_fast_downward_with_domain_constants():
    d, p = briefcase_with_a_constant()
    plan = Oracle(d, p.objects, engine="fast-downward").plan(p.init, p.goal)
    assert len(plan) == PROBLEMS["briefcase-3"][1]
    sem = Semantics(d, p.objects)
    s = p.init
    for a in plan.actions:
        s = sem.apply(s, a)
    assert holds(p.goal, s.atoms)
