"""graspable/reachable/placeable in the simulated room come from the robot's clouds and model
(issue 13), and the skills execute what they found: the grasp graspable sampled, the release
point placeable chose, the base pose the inverted reachability map proposed."""

from __future__ import annotations

import math

import numpy as np
import pytest

import ialp.sim  # noqa: F401  (offscreen GL)
from ialp.pddl import parse_action
from ialp.sim.world import SimConfig, SimWorld
from ialp.tasks import get_task


@pytest.fixture(scope="module")
def world():
    w = SimWorld(SimConfig(perception="map", lookup="words"))
    yield w
    w.close()


def act(world, task, text):
    r = world.execute(parse_action(text, task.domain, task.objects))
    return r, world.observe()


def fact(obs, pred, name):
    return next(p for p in obs.percepts if p.predicate == pred and p.args == (name,))


def test_the_three_predicates_come_from_perception_with_evidence(world):
    task = get_task("place_box")
    obs = world.reset(task)
    for pred in ("graspable", "reachable", "placeable"):
        for p in (q for q in obs.percepts if q.predicate == pred):
            assert p.source.startswith("perception:") and "privileged" not in p.evidence, p
            assert 0.0 <= p.confidence <= 1.0
    box = fact(obs, "graspable", "paper_box")
    assert box.value and box.evidence["grasps"] >= 1 and box.evidence["best"]["score"] > 0
    assert not fact(obs, "graspable", "wooden_table").value  # furniture is not grasped
    table = fact(obs, "placeable", "black_table")
    assert table.value and abs(table.evidence["release"][2] - 0.75) < 0.03
    # the release point lies on the table's top (the truth is only read to check)
    with world.privileged_only():
        lo, hi = world.object_aabb("black_table")
    x, y, _ = table.evidence["release"]
    assert lo[0] <= x <= hi[0] and lo[1] <= y <= hi[1]
    assert not fact(obs, "placeable", "paper_box").value


def test_grasp_and_place_execute_what_perception_chose(world):
    task = get_task("place_box")
    world.reset(task)
    act(world, task, "(move paper_box)")
    _r, obs = act(world, task, "(scan paper_box)")
    assert fact(obs, "reachable", "paper_box").value
    chosen = world.manip.chosen_grasp["paper_box"]
    r, obs = act(world, task, "(grasp paper_box)")
    assert r.ok and world.privileged()["grasps"] >= 1
    # the hand went to the chosen grasp: it holds the box there
    assert world._held is not None and world._held.obj == "paper_box"
    assert chosen.grasp is not None and chosen.arms[0] in world._held.arms
    assert world.manip.held == "paper_box" and world.manip.held_size is not None
    assert len(world.manip.cloud("paper_box")[0]) == 0  # its points left with it
    act(world, task, "(move black_table)")
    _r, obs = act(world, task, "(scan black_table)")
    place = fact(obs, "placeable", "black_table")
    assert place.value
    assert place.evidence["footprint_m"] == pytest.approx(world.manip.held_size[0])
    release = np.array(world.manip.release["black_table"].release)
    r, obs = act(world, task, "(place paper_box black_table)")
    assert r.ok
    with world.privileged_only():
        lo, hi = world.object_aabb("paper_box")
    assert np.hypot(*((lo[:2] + hi[:2]) / 2 - release[:2])) < 0.3  # one of the free places
    assert world.manip.held is None


def test_adjust_drives_to_the_base_pose_the_inverted_map_proposes(world):
    task = get_task("place_box")
    world.reset(task)
    act(world, task, "(move paper_box)")
    # step back along the heading: the box is still near but out of the arm's reach
    x, y, yaw = world._robot.base
    world._robot.base = np.array([x - 0.35 * math.cos(yaw), y - 0.35 * math.sin(yaw), yaw])
    world._apply_robot()
    world._detected.clear()
    world.mapper.forget_view()
    world.observe()
    _r, _obs = act(world, task, "(scan paper_box)")
    proposed = world.manip.propose_base("paper_box", world._robot.base)
    assert proposed
    r, _obs = act(world, task, "(adjust paper_box)")
    assert r.ok
    assert world.privileged()["adjust_to"] == [
        round(proposed[0].x, 2),
        round(proposed[0].y, 2),
        round(proposed[0].yaw, 2),
    ]
    assert np.allclose(world._robot.base[:2], [proposed[0].x, proposed[0].y], atol=1e-6)


def test_an_item_not_seen_closely_keeps_the_domains_convention(world):
    task = get_task("take_pillbox")
    obs = world.reset(task)
    pill = fact(obs, "graspable", "pill_box")  # in the shut drawer: no points of it yet
    assert pill.value and pill.confidence == 0.5 and pill.evidence["observed"] is False
    reach = fact(obs, "reachable", "pill_box")
    assert not reach.value and reach.evidence["reason"]
