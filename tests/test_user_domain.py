"""A domain written outside ialp, with predicate names of its own, runs end to end.

Without metadata every predicate is promptable (asked of the LLM) and nothing is perceived; with
``kitchen.roles.toml`` beside the ``.pddl`` the symbolic world senses what the metadata says
and the planners reach the goal.
"""

from __future__ import annotations

import logging
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from ialp.augment import AugmentConfig
from ialp.errors import DomainError
from ialp.llm.scripted import ScriptedBackend
from ialp.loop import run_episode
from ialp.pddl import load_domain
from ialp.pddl.roles import parse_roles
from ialp.planner import IALPPlanner, planner_config
from ialp.tasks import load_task
from ialp.world import SymbolicWorld

KITCHEN = Path(__file__).parent / "data" / "kitchen"
EXTRACTION = '{"object_name": "cup", "related_object_name": "counter", "other_object_names": []}'


def _replies(prompt, n):
    last = prompt[-1].content
    if last.startswith("The instruction:"):
        return [EXTRACTION] * n
    return ["(carrying cup)"] * n  # the goal, when it is generated


def _episode(task, preset="default", **augment):
    be = ScriptedBackend(_replies)
    planner = IALPPlanner(
        be, task.domain, planner_config(preset),
        AugmentConfig(matcher="lexical", **augment), task_name=task.name,
    )  # fmt: skip
    return run_episode(SymbolicWorld(), planner, task, max_steps=10)


def test_without_metadata_it_runs_asks_the_llm_and_warns(tmp_path, caplog):
    for f in ("kitchen.pddl", "pick_cup.toml"):
        shutil.copy(KITCHEN / f, tmp_path / f)
    with caplog.at_level(logging.WARNING):
        task = load_task(tmp_path / "pick_cup.toml")
        assert task.domain.roles == {}
        assert SymbolicWorld().reset(task).percepts == ()  # nothing is perceived
        res = _episode(task, goal="generate")
    assert res.ended_by in ("alert", "stop", "step-limit") and res.steps >= 1
    text = caplog.text
    assert "has no roles file" in text and "no role in its metadata" in text


@pytest.mark.parametrize("preset", ["default", "llm"])
def test_with_metadata_the_world_senses_it_and_the_planners_reach_the_goal(preset):
    task = load_task(KITCHEN / "pick_cup.toml")
    assert task.domain.with_role("sensed") == ("near", "carrying", "sits")
    obs = SymbolicWorld().reset(task)
    sources = {p.atom.predicate: p.source for p in obs.percepts}
    assert sources == {
        "route": "perception:path-planner",
        "seen": "perception:detector",
        "near": "world-sensor:odometry",
        "carrying": "world-sensor:gripper",
        "sits": "world-sensor:detector",
    }
    res = _episode(task, preset, goal="generate")
    assert res.success, res.actions
    assert res.actions == ("(walk counter)", "(look cup counter)", "(take cup counter)", "(stop)")


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ('[predicates.nera]\nrole = "sensed"', "no predicate 'nera'.*did you mean 'near'"),
        ('[predicates.near]\nrole = "seen"', "role 'seen'; accepted: grounding, sensed"),
        ('[predicates.near]\nrole = "sensed"\nsource = "x"', "unknown field.*source"),
        ('[predicates.near]\nrole = "sensed"\ngloss = "{1} is near"', "gloss uses \\{1\\}"),
        ("[roles]", "unknown section"),
        ("near = 1", "unknown section"),
        ("not toml [", "not valid TOML"),
    ],
)
def test_bad_roles_files_name_the_field_and_what_is_accepted(text, match):
    domain = load_domain(KITCHEN / "kitchen.pddl")
    with pytest.raises(DomainError, match=match):
        parse_roles(text, domain, source="k.roles.toml")


@pytest.mark.integration
def test_ialp_run_on_the_kitchen_domain_with_the_embedded_model(tmp_path):
    exe = Path(sys.executable).with_name("ialp")
    trace = tmp_path / "t.jsonl"
    proc = subprocess.run(
        [str(exe), "run", str(KITCHEN / "pick_cup.toml"), "--trace", str(trace)],
        capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert "Traceback" not in proc.stderr, proc.stderr
    assert proc.returncode == 0, proc.stdout
    assert "SUCCESS" in proc.stdout
