from __future__ import annotations

import math

from ialp.pddl import GroundAction, semantics_for
from ialp.planner.gate import FeasibilityGate
from ialp.planner.grammar import action_grammar
from ialp.planner.heuristic import h_add
from ialp.tasks import get_task


def test_gate_passing_set_and_switches():
    t = get_task("take_jacket")
    sem = semantics_for(t.domain, tuple(sorted(set(t.objects))))
    gate = FeasibilityGate(sem)
    passing = gate.passing(t.init, t.goal)
    assert all(a.name == "move" for a in passing[:-1]) and passing[-1] == GroundAction("alert")
    assert GroundAction("stop") not in passing
    lax = FeasibilityGate(sem, stop_needs_goal=False)
    assert lax.judge(t.init, t.goal, GroundAction("stop")).passed


def test_h_add_is_zero_at_goal_and_decreases_along_the_plan():
    t = get_task("take_pillbox")
    sem = semantics_for(t.domain, tuple(sorted(set(t.objects))))
    s = t.init
    values = [h_add(sem, s, t.goal)]
    for a in t.reference_plan[:-1]:
        s = sem.apply(s, a)
        values.append(h_add(sem, s, t.goal))
    assert values[-1] == 0.0
    assert values[0] > values[-2] > 0
    no_find = s.without(["find"]).with_changes(delete=[a for a in s.atoms if a.predicate == "at"])
    assert math.isinf(h_add(sem, no_find.without(["holding"]), t.goal))


def test_grammar_lists_only_type_correct_arguments():
    t = get_task("lift_bucket")
    g = action_grammar(t.domain, t.relevant_objects())
    lift = next(line for line in g.splitlines() if line.startswith("root"))
    assert '"(lift" " " t-heavy " " t-surface ")"' in lift
    assert 't-heavy ::= "blue_bucket"' in g
