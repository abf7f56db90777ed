"""IALPPlanner over the symbolic world with the scripted test double (no real model)."""

from __future__ import annotations

import json

from ialp.augment.augmenter import AugmentConfig
from ialp.llm.scripted import ScriptedBackend
from ialp.loop import run_episode
from ialp.planner.agent import IALPPlanner
from ialp.planner.core import planner_config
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
    assert "goal_selection" in first["augment"] and "goal_selection" not in second["augment"]
    sources = {f["source"].split(":")[0] for f in first["facts"]}
    assert {"perception", "world-sensor", "llm"} <= sources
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
