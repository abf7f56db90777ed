from __future__ import annotations

import csv
import io

import pytest

from ialp.bench.ablation import (
    ABLATION_CONFIGS,
    NULL_CONFIGS,
    observation_sets,
    observation_space,
    run_ablation,
    summarize,
    write_ablation,
)
from ialp.errors import ConfigError, UnknownNameError
from ialp.llm.scripted import ScriptedBackend
from ialp.pddl.semantics import semantics_for
from ialp.tasks import get_task


def test_observation_sets_are_seeded_and_each_atom_true_about_half_the_time():
    t = get_task("place_box")
    objs = t.relevant_objects()
    a = observation_sets(t, 40, seed=0, objects=objs)
    assert a == observation_sets(t, 40, seed=0, objects=objs)
    assert a != observation_sets(t, 40, seed=1, objects=objs)
    sem = semantics_for(t.domain, tuple(sorted(set(objs))))
    atoms = [x for x in sem.atoms_possible() if len(set(x.args)) == len(x.args)]
    # every state is drawn from exactly these atoms, each true with probability 0.5
    assert all(s.atoms <= set(atoms) for s in a)
    fraction = sum(len(s) for s in a) / (len(a) * len(atoms))
    assert 0.45 < fraction < 0.55, fraction


def test_spaces_all_and_relevant_and_instruction_needs_an_llm():
    t = get_task("take_pillbox")
    assert observation_space(t, "all")[0] == t.objects and len(t.objects) == 14
    rel, record = observation_space(t, "relevant")
    assert {o.name for o in rel} == {"pill_box", "drawer", "user"}
    assert record["source"] == "judge's data"
    with pytest.raises(ConfigError, match="needs an LLM"):
        observation_space(t, "instruction")
    with pytest.raises(UnknownNameError, match="instruction"):
        observation_space(t, "instructions")


def test_instruction_space_comes_from_the_extraction_and_adds_missing_goal_objects():
    t = get_task("take_pillbox")
    # the model names the pill box and the drawer but not the user ("me")
    be = ScriptedBackend(
        ['{"object_name": "pill_box", "related_object_name": "drawer", "other_object_names": []}']
    )
    from ialp.augment.embed import default_embedder
    from ialp.augment.matching import ObjectMatcher

    objs, record = observation_space(
        t, "instruction", backend=be, matcher=ObjectMatcher(default_embedder("lexical"))
    )
    names = {o.name for o in objs}
    assert {"pill_box", "drawer", "user"} <= names
    assert "user" in record["goal_objects_added"] and "pill_box" not in record["goal_objects_added"]


def test_classical_is_always_executable_and_optimal_and_the_nulls_are_not(tmp_path):
    rows, outcomes = run_ablation(None, configs=list(NULL_CONFIGS), n_obs=6, space="relevant")
    by = {r.config: r for r in rows if r.task == "all"}
    oracle = by["classical"]
    assert oracle.executable == 1.0 and oracle.optimal == 1.0 and oracle.correct_alert == 1.0
    assert oracle.optimal_open == 1.0 and oracle.open > 0
    # the uniform choice is feasible but rarely optimal where a real choice is needed
    assert by["uniform"].executable == 1.0 and by["uniform"].optimal_open < 0.7
    # the heuristic's alerts come from h_add = inf: it alerts exactly where h_add is infinite
    assert by["heuristic"].correct_alert is None or by["heuristic"].correct_alert >= 0.5
    for r in rows:
        assert r.open <= r.solvable and r.solvable + r.unsolvable == r.n
        assert r.optimal_ci[0] <= (r.optimal or 0) <= r.optimal_ci[1] or r.optimal is None
    paths = write_ablation(rows, outcomes, tmp_path, model="-", space="relevant")
    assert paths["plot"].stat().st_size > 10_000
    md = paths["markdown"].read_text()
    assert "| classical (oracle) | all | relevant | 100% (" in md and "n=30 |" in md
    table = list(csv.DictReader(io.StringIO(paths["csv"].read_text())))
    assert {"optimal_open", "open", "unsolvable", "space"} <= set(table[0])


def test_optimal_where_the_goal_does_not_hold_counts_only_those_sets():
    _, outcomes = run_ablation(None, configs=["heuristic"], n_obs=8, space="relevant")
    (row,) = [r for r in summarize(outcomes) if r.task == "all"]
    open_ = [o for o in outcomes if o.solvable and not o.goal_holds]
    assert row.open == len(open_)
    assert row.optimal_open == pytest.approx(sum(o.optimal for o in open_) / len(open_))
    # where the goal holds, stop is the one optimal action and the heuristic takes it
    done = [o for o in outcomes if o.goal_holds]
    assert done and all(o.action == "(stop)" and o.optimal for o in done)


def test_llm_variants_run_with_a_scripted_backend():
    be = ScriptedBackend(lambda prompt, n: ["(alert)"] * n)
    rows, outcomes = run_ablation(
        be, configs=["ialp", "no-feasibility"], tasks=["take_jacket"], n_obs=4, space="relevant"
    )
    assert {o.action for o in outcomes} == {"(alert)"}
    total = next(r for r in rows if r.task == "all" and r.config == "ialp")
    assert total.executable == 1.0  # alert is always executable: why optimal is reported
    assert total.optimal in (0.0, None) and total.optimal_open in (0.0, None)


def test_every_config_has_a_distinct_label():
    distinct = list({repr(c): c for c in ABLATION_CONFIGS.values()}.values())
    labels = [c.label() for c in distinct]
    assert all(labels) and len(set(labels)) == len(labels)
    assert {"uniform", "heuristic", "classical"} <= set(ABLATION_CONFIGS)


def test_the_judge_needs_no_search_for_relaxed_unreachable_goals_and_falls_back_to_fd(monkeypatch):
    from ialp.bench import ablation
    from ialp.errors import PlannerError
    from ialp.pddl.model import State
    from ialp.pddl.oracle import Oracle

    t = get_task("place_box")
    objs = t.relevant_objects()
    empty = State()  # nothing found: no path anywhere, so h_add is infinite
    assert not ablation._judge(t, objs, empty).solvable
    calls = []
    original = Oracle.optimal_next_actions

    def bfs_gives_up(self, state, goal):
        calls.append(self.engine)
        if self.engine == "bfs":
            raise PlannerError("the oracle gave up after 500000 states")
        return original(self, state, goal)

    monkeypatch.setattr(Oracle, "optimal_next_actions", bfs_gives_up)
    names = {o.name for o in objs}
    start = State.of(a for a in t.init.atoms if set(a.args) <= names)  # solvable: the task
    judged = ablation._judge(t, objs, start)
    assert calls == ["bfs", "fast-downward"]
    assert judged.distance == 6 and {str(a) for a in judged.actions} == {
        "(move paper_box)",
        "(move wooden_table)",
    }  # the same answer as breadth-first search gives
