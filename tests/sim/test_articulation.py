"""Opening a door or a drawer with the hand on its handle: the hand follows the handle in
steps that shrink where the arm lags, and where the arm can no longer follow, the base steps
after the handle as a mobile manipulator does (issue 13: a door the arm alone turned 0.16 rad)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import ialp.sim  # noqa: F401  (offscreen GL)
from ialp.pddl import parse_action
from ialp.sim import perception, skills
from ialp.sim.world import SimConfig, SimWorld
from ialp.tasks import get_task


@pytest.fixture(scope="module")
def world():
    w = SimWorld(SimConfig(perception="privileged"))
    yield w
    w.close()


def act(world, task, text):
    return world.execute(parse_action(text, task.domain, task.objects))


def test_the_walk_halves_its_step_up_to_where_the_arm_lags():
    limit = 0.37  # the arm keeps the grip up to here
    reached = skills._walk(0.0, math.radians(72), "hinge", lambda q: q <= limit)
    assert limit - skills._MIN_STEP["hinge"] <= reached <= limit
    assert skills._walk(0.0, 0.4, "slide", lambda q: True) == pytest.approx(0.4)
    assert skills._walk(0.4, 0.0, "slide", lambda q: q >= 0.1) == pytest.approx(0.1, abs=0.005)
    assert skills._walk(0.0, 0.4, "slide", lambda q: False) == 0.0


def test_the_base_steps_after_a_door_the_arm_alone_cannot_follow(world):
    task = get_task("take_jacket")
    world.reset(task, seed=0)
    assert act(world, task, "(move door)").ok
    x, y, yaw = world._robot.base
    # 10 cm further back than move puts it: the arm reaches the handle but not its arc
    world._robot.base = np.array([x - 0.1 * math.cos(yaw), y - 0.1 * math.sin(yaw), yaw])
    world._apply_robot()
    assert act(world, task, "(scan door)").ok
    start = world._robot.base.copy()
    r = act(world, task, "(rotate door)")
    assert r.ok, r
    assert perception.is_open(world, "door")
    p = world.privileged()
    steps = p["base_followed_m"]
    assert steps and all(0 < s <= max(skills._BASE_STEPS) + 0.01 for s in steps)
    end = world._robot.base
    assert np.linalg.norm(end[:2] - start[:2]) <= skills._BASE_FOLLOW + 1e-9
    assert end[2] == pytest.approx(start[2])  # it steps, it does not turn
    assert world.collision_grid().is_free(tuple(end[:2]))
    assert r.durations["navigation"] > 0
    # the door stays where the hand left it: open
    world._settle(0.5)
    assert perception.is_open(world, "door")


def test_with_map_perception_a_door_scan_looks_at_hand_height_and_it_opens(monkeypatch):
    w = SimWorld(SimConfig(perception="map", lookup="words"))
    try:
        task = get_task("take_jacket")
        w.reset(task, seed=0)
        assert act(w, task, "(move door)").ok
        # what the map has of a door may be its top (seen from close by, from below)
        inst = w.mapper.match("door").instance
        c = inst.centroid(w.mapper.map.size)
        high = np.array([c[0], c[1], 1.7])
        monkeypatch.setattr(inst, "centroid", lambda size: high)
        assert act(w, task, "(scan door)").ok
        j = w._robot.joints
        local = w.base_frame_point(high)
        head = np.array([0.18, 0.0, 1.1 + j["torso_lift_joint"]])
        flat = math.hypot(local[0] - head[0], local[1] - head[1])
        assert j["head_2_joint"] == pytest.approx(math.atan2(1.0 - head[2], flat), abs=1e-6)
        obs = w.observe()
        g = next(p for p in obs.percepts if p.predicate == "graspable" and p.args == ("door",))
        assert g.value and "handle" in g.evidence, g.evidence
        assert act(w, task, "(rotate door)").ok
        assert perception.is_open(w, "door")
    finally:
        w.close()
