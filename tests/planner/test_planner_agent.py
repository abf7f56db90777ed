"""IALPPlanner over the symbolic world with the scripted test double (no real model)."""

from __future__ import annotations

import json

from ialp.augment.augmenter import AugmentConfig
from ialp.llm.scripted import ScriptedBackend
from ialp.loop import run_episode
from ialp.planner import planner_config
from ialp.planner.agent import IALPPlanner
from ialp.tasks import get_task
from ialp.trace import read_trace
from ialp.world import SymbolicWorld

EXTRACTION = (
    '{"object_name": "paper_box", "related_object_name": "wooden_table", '
    '"other_object_names": ["black_table"]}'
)


def make(task, **augment):
    # generate() calls: the object extraction; everything else is scored
    be = ScriptedBackend([EXTRACTION])
    cfg = planner_config("default")
    planner = IALPPlanner(
        be, task.domain, cfg, AugmentConfig(matcher="lexical", **augment), task_name=task.name
    )
    return be, planner


def test_episode_trace_records_sources_cache_and_reuse(tmp_path):
    task = get_task("place_box")
    _, planner = make(task)
    trace = tmp_path / "t.jsonl"
    res = run_episode(SymbolicWorld(), planner, task, trace_path=trace, max_steps=12)
    steps = [r for r in read_trace(trace) if r["kind"] == "step"]
    first, second = steps[0], steps[1]
    # setup (extraction, goal) happens once; later steps reuse it
    assert first["augment"]["setup_reused"] is False and second["augment"]["setup_reused"]
    assert "goal_reading" in first["augment"] and "goal_reading" not in second["augment"]
    sources = {f["source"].split(":")[0] for f in first["facts"]}
    assert {"perception", "world-sensor", "instruction"} <= sources  # the box: stated
    assert any(f["source"] == "belief" for f in second["facts"])
    assert first["problem"].startswith("(define (problem current)")
    assert all("candidates" in s["decision"] for s in steps)
    assert res.steps == len(steps)
    json.dumps(steps)  # JSON-clean


def test_faithful_asks_everything_every_step():
    task = get_task("take_jacket")
    be = ScriptedBackend(lambda prompt, n: [EXTRACTION.replace("paper_box", "blue_jacket")] * n)
    planner = IALPPlanner(
        be,
        task.domain,
        planner_config("default"),
        AugmentConfig(matcher="lexical", faithful=True),
        task_name=task.name,
    )
    obs = SymbolicWorld().reset(task)
    planner.reset(task.instruction, obs)
    d1 = planner.get_action(obs)
    d2 = planner.get_action(obs)
    assert d1.augment["setup_reused"] is False and d2.augment["setup_reused"] is False
    assert d2.llm_calls >= 3  # extraction, checks, goal, relations, the planner


def test_unparseable_extraction_alerts_with_the_reason():
    task = get_task("place_box")
    be = ScriptedBackend(["not json at all"])
    planner = IALPPlanner(
        be, task.domain, planner_config("default"), AugmentConfig(matcher="lexical")
    )
    obs = SymbolicWorld().reset(task)
    planner.reset(task.instruction, obs)
    d = planner.get_action(obs)
    assert d.action.name == "alert" and "could not be extracted" in d.reason


def _oscillating_backend() -> ScriptedBackend:
    """Extraction for the pill box task, then actions that open and close the drawer forever
    (what a small model did in an episode: pull, push, pull, push, ...)."""
    extraction = (
        '{"object_name": "pill_box", "related_object_name": "drawer", '
        '"other_object_names": ["user"]}'
    )

    def rule(prompt, n):
        if "as JSON" in prompt[0].content:
            return [extraction] * n
        text = prompt[-1].content
        init = text.split(":init", 1)[-1].split(":goal", 1)[0]
        if "(at drawer)" not in init:
            return ["(move drawer)"] * n
        if "(detected drawer)" not in init:
            return ["(scan drawer)"] * n
        return ["(push drawer)" if "(opened drawer)" in init else "(pull drawer)"] * n

    return ScriptedBackend(rule)


def _oscillation_episode(avoid_cycles: bool, trace):
    task = get_task("take_pillbox")
    planner = IALPPlanner(
        _oscillating_backend(),
        task.domain,
        planner_config("paper"),
        AugmentConfig(matcher="lexical"),
        task_name=task.name,
        avoid_cycles=avoid_cycles,
    )
    return run_episode(SymbolicWorld(), planner, task, max_steps=12, trace_path=trace)


def test_without_the_cycle_guard_the_oscillation_runs_to_the_step_limit(tmp_path):
    res = _oscillation_episode(False, tmp_path / "t.jsonl")
    assert res.ended_by == "step-limit"
    assert list(res.actions[-4:]) == ["(pull drawer)", "(push drawer)"] * 2


def test_cycle_guard_refuses_to_go_round_again_and_records_why(tmp_path):
    res = _oscillation_episode(True, tmp_path / "t.jsonl")
    # pull and push once each; back in the same state, pull again is refused
    assert res.actions.count("(pull drawer)") == 1 and res.actions.count("(push drawer)") == 1
    assert res.ended_by == "alert" and res.steps < 12
    steps = [r for r in read_trace(tmp_path / "t.jsonl") if r["kind"] == "step"]
    refused = [c for s in steps for c in s["decision"]["candidates"] if c["verdict"] == "cycle"]
    assert refused and "same state" in refused[0]["reason"]


class _ReadsTheInstructionAsTheState(ScriptedBackend):
    """Answers "on" for the paper box and the black table, where the instruction says the box
    has to go: the mistake a tiny model makes (the scores of everything else are the double's)."""

    def score(self, prefix, continuations, *, include_end=False):
        out = super().score(prefix, continuations, include_end=include_end)
        if "between paper box and black table" in prefix[-1].content:
            from dataclasses import replace as _replace

            out = [_replace(s, logprob=-0.01 if s.text == "on" else -20.0) for s in out]
        return out


def test_a_goal_the_llm_wrongly_believes_done_is_still_a_candidate(tmp_path):
    task = get_task("place_box")
    be = _ReadsTheInstructionAsTheState([EXTRACTION])
    planner = IALPPlanner(
        be, task.domain, planner_config("default"), AugmentConfig(matcher="lexical",
        goal="score-pmi"), task_name=task.name,
    )  # fmt: skip
    trace = tmp_path / "t.jsonl"
    run_episode(SymbolicWorld(), planner, task, trace_path=trace, max_steps=1)
    first = next(r for r in read_trace(trace) if r["kind"] == "step")
    believed = {f["atom"] for f in first["facts"] if f["value"] and f["source"] == "llm"}
    assert "(on paper_box black_table)" in believed  # the double made the mistake...
    texts = {c["text"] for c in first["augment"]["goal_selection"]["candidates"]}
    assert "(on paper_box black_table)" in texts  # ...and the goal was not thrown away


def test_with_the_reading_a_requested_relation_is_not_asked_and_not_believed(tmp_path):
    task = get_task("place_box")
    be = _ReadsTheInstructionAsTheState([EXTRACTION])
    planner = IALPPlanner(
        be, task.domain, planner_config("default"), AugmentConfig(matcher="lexical"),
        task_name=task.name,
    )  # fmt: skip
    trace = tmp_path / "t.jsonl"
    run_episode(SymbolicWorld(), planner, task, trace_path=trace, max_steps=1)
    first = next(r for r in read_trace(trace) if r["kind"] == "step")
    facts = {f["atom"]: f for f in first["facts"]}
    asked = facts["(on paper_box black_table)"]
    assert asked["value"] is False and asked["source"] == "instruction"
    stated = facts["(on paper_box wooden_table)"]
    assert stated["value"] is True and stated["source"] == "instruction"
    assert first["augment"]["goal_reading"]["goal"] == "(on paper_box black_table)"


def test_a_relation_read_off_the_instruction_is_not_taken_for_done():
    task = get_task("place_box")
    goal = "(on paper_box black_table)"

    def first_decision(**augment):
        be = _ReadsTheInstructionAsTheState([EXTRACTION, goal])  # extraction, then the goal
        planner = IALPPlanner(
            be, task.domain, planner_config("default"),
            AugmentConfig(matcher="lexical", goal="generate", **augment), task_name=task.name,
        )  # fmt: skip
        obs = SymbolicWorld().reset(task)
        planner.reset(task.instruction, obs)
        return planner.get_action(obs)

    d = first_decision()
    assert d.augment["goal"] == goal and d.augment["overridden"] == [goal]
    fact = next(f for f in d.facts if str(f.atom) == goal)
    assert fact.value is False and "instruction asks" in fact.evidence["overridden"]
    assert str(d.action) != "(stop)"
    # switched off, the belief says the goal holds already (so the gate would let stop pass)
    d = first_decision(goal_not_done=False)
    assert "overridden" not in d.augment
    assert next(f for f in d.facts if str(f.atom) == goal).value is True
