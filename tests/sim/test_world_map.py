"""The simulated room with map perception (``perception=map``): find/at/detected from the
robot's own voxel map, A* and the masks of its scans, never from the simulator's state."""

from __future__ import annotations

import pytest

import ialp.sim  # noqa: F401  (offscreen GL)
from ialp.cli import main
from ialp.pddl import parse_action
from ialp.sim.world import SimConfig, SimWorld
from ialp.tasks import get_task, iter_tasks
from ialp.world.guard import observation_problems


@pytest.fixture(scope="module")
def world():
    w = SimWorld(SimConfig(perception="map", lookup="words"))
    yield w
    w.close()


def act(world, task, text):
    r = world.execute(parse_action(text, task.domain, task.objects))
    return r, world.observe()


def test_find_at_detected_come_from_the_map(world):
    task = get_task("take_pillbox")
    obs = world.reset(task)
    assert world.privileged()["mapping_sweep"]["frames"] == 24
    mapped = [p for p in obs.percepts if p.predicate in ("at", "find", "detected")]
    assert mapped
    for p in mapped:
        assert p.source.endswith("+sim-labels") and p.source.startswith("perception:"), p
        assert "privileged" not in p.evidence
    find = {p.args[0]: p for p in mapped if p.predicate == "find"}
    assert find["drawer"].value and find["drawer"].evidence["path_m"] > 0
    # the pill box lies in the shut drawer: nothing in the map matches it
    assert not find["pill_box"].value
    assert "nothing in the map matches" in find["pill_box"].evidence["reason"]
    manip = [p for p in obs.percepts if p.predicate in ("graspable", "reachable", "placeable")]
    assert manip
    for p in manip:  # from the robot's clouds and model (issue 13), never the simulator
        assert p.source.startswith("perception:") and "privileged" not in p.evidence, p
    others = [p for p in obs.percepts if p.predicate == "opened"]
    assert others and all(p.source.startswith("privileged:") for p in others)
    assert observation_problems(obs, world.true_state()) == []


def test_the_drawer_opens_and_the_pill_box_is_mapped(world):
    task = get_task("take_pillbox")
    world.reset(task)
    for text in ("(move drawer)", "(scan drawer)", "(pull drawer)"):
        r, obs = act(world, task, text)
        assert r.ok, (text, r.reason)
    r, obs = act(world, task, "(scan pill_box)")
    assert r.ok and world.privileged()["scan"]["pixels"] >= 30
    assert obs.percept("detected", ("pill_box",)).value
    assert obs.percept("find", ("pill_box",)).value
    assert obs.percept("at", ("pill_box",)).value


def test_the_drive_stops_before_what_the_map_missed(world):
    task = get_task("place_box")
    world.reset(task)
    # put the bucket in the way after the robot mapped the room (ground truth, for the test)
    adr = world._built.free_qpos["blue_bucket"]
    world._built.data.qpos[adr : adr + 2] = (0.9, 0.75)
    world._settle(0.2)
    world._rasterise(world._grid)
    r, _ = act(world, task, "(move paper_box)")
    assert r.failure == "blocked", r.reason
    assert "collision_ahead" in world.privileged()
    # the frame it took now shows the bucket where it is: the next plan goes round it
    r, _obs = act(world, task, "(move paper_box)")
    assert r.ok, r.reason


def test_shuffle_moves_the_portable_objects_before_the_robot_maps_them():
    w = SimWorld(SimConfig(lookup="words", shuffle=True))
    try:
        task = get_task("place_box")
        obs = w.reset(task, seed=2)
        moved = w.privileged()["shuffled"]
        assert set(moved) == {"paper_box", "book"}  # the portable objects resting on tables
        truth = w.true_state().atoms
        for obj, table in moved.items():
            assert any(a.predicate == "on" and a.args == (obj, table) for a in truth)
        assert obs.percept("find", ("paper_box",)).value
        again = w.reset(task, seed=2)
        assert w.privileged()["shuffled"] == moved and again.percepts == obs.percepts
    finally:
        w.close()


@pytest.mark.integration
@pytest.mark.parametrize("task", [t.name for t in iter_tasks(None)])
def test_every_reference_plan_replays_with_map_perception(task, tmp_path, capsys):
    rc = main(["replay", task, "--world-option", "perception=map", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert rc == 0, out
