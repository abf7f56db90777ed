"""A user's own room: a scene file named by a task file next to it, replayed as skills."""

from __future__ import annotations

from pathlib import Path

from ialp.cli import main
from ialp.pddl.model import GroundAction
from ialp.sim.world import SimWorld
from ialp.tasks import load_task

SCENE = """
name = "corner"
description = "a table with a cup, and a wall"
size = [4.0, 4.0]
[robot]
start = [-1.5, -1.2, 90]

[[object]]
name = "table"
type = "surface"
shape = "table"
pose = [1.0, 0.0, 0]
size = [0.6, 0.6, 0.75]

[[object]]
name = "cup"
type = "portable"
shape = "cylinder"
on = "table"
pose = [0.8, 0.05, 0]
size = [0.07, 0.07, 0.1]
mass = 0.2

[[object]]
name = "wall"
shape = "wall"
pose = [0.0, 2.0, 0]
size = [4.0, 0.1, 2.0]
"""

TASK = """
name = "fetch_cup"
title = "Fetch cup"
instruction = "Pick up the cup on the table."
domain = "room"
scene = "corner.toml"

[objects]
table = "surface"
cup = "portable"

[state]
init = ["(on cup table)", "(find table)", "(find cup)", "(graspable cup)", "(reachable cup)"]

[judge]
goal = "(holding cup)"
reference_plan = ["(move cup)", "(scan cup)", "(grasp cup)", "(stop)"]
"""


def _files(tmp_path: Path) -> Path:
    (tmp_path / "corner.toml").write_text(SCENE)
    task = tmp_path / "fetch_cup.toml"
    task.write_text(TASK)
    return task


def test_a_task_file_names_its_own_scene_and_replays(tmp_path, capsys):
    task_file = _files(tmp_path)
    rc = main(["replay", str(task_file), "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert rc == 0, out
    assert "goal reached" in out


def test_actions_the_world_cannot_act_on_are_not_understood(tmp_path):
    task = load_task(_files(tmp_path))
    w = SimWorld()
    try:
        w.reset(task)
        assert w.execute(GroundAction("grasp", ("teapot",))).failure == "not_understood"
        assert w.execute(GroundAction("fly", ("cup",))).failure == "not_understood"
        assert w.execute(GroundAction("move", ())).failure == "not_understood"
        assert "not an action of this world" in w.privileged()["why"]
    finally:
        w.close()
