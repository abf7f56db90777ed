"""The simulated room: what the robot senses, every skill's success and its failure modes,
physics that matters for the tasks, and the fence around privileged state."""

from __future__ import annotations

import numpy as np
import pytest

import ialp.sim  # noqa: F401  (offscreen GL)
from ialp.errors import ConfigError
from ialp.pddl import parse_action
from ialp.pddl.logic import Atom
from ialp.sim.world import SimConfig, SimWorld
from ialp.tasks import get_task
from ialp.world.guard import observation_problems


@pytest.fixture(scope="module")
def world():
    # the stand-in perception throughout: map perception has its own tests (test_world_map)
    w = SimWorld(SimConfig(perception="privileged"))
    yield w
    w.close()


def run(world, task_name, *actions, **options):
    task = get_task(task_name)
    obs = world.reset(task, seed=options.pop("seed", 0), options=options or None)
    results = []
    for text in actions:
        r = world.execute(parse_action(text, task.domain, task.objects))
        results.append(r)
        obs = world.observe()
    return obs, results


def percept(obs, text):
    pred, *args = text.strip("()").split()
    p = obs.percept(pred, tuple(args))
    assert p is not None, text
    return p


def codes(results):
    return [r.failure or "ok" for r in results]


def test_the_observation_is_what_the_robot_senses(world):
    task = get_task("place_box")
    obs = world.reset(task)
    (frame,) = obs.frames
    assert frame.rgb.shape == (240, 320, 3) and frame.rgb.dtype == np.uint8
    assert frame.depth.shape == (240, 320) and frame.depth.dtype == np.float32
    assert frame.segmentation.shape == (240, 320)
    assert set(frame.labels.values()) <= set(task.object_names())
    assert frame.intrinsics[2:] == (160.0, 120.0)
    pts = frame.point_cloud(stride=4)
    assert pts.shape[1] == 3 and len(pts) > 1000
    assert obs.robot_pose == pytest.approx(load_start())
    assert "torso_lift_joint" in obs.proprioception
    assert {"gripper_right_closed", "gripper_left_closed"} <= set(obs.proprioception)
    for p in obs.percepts:
        assert p.predicate not in ("on", "in"), "relations are the LLM's to answer"
        if p.predicate == "holding":
            assert p.source == "world-sensor:gripper"
        elif p.predicate == "detected":
            assert p.source == "perception:segmentation"
        else:  # stand-ins until perception computes them from the frames
            assert p.source.startswith("privileged:"), p
            assert p.evidence["privileged"] is True
    assert observation_problems(obs, world.true_state()) == []


def load_start():
    from ialp.sim.scene import load_scene

    return load_scene("room").start


def test_the_point_cloud_lands_on_the_object(world):
    _obs, res = run(world, "place_box", "(move paper_box)", "(scan paper_box)")
    assert codes(res) == ["ok", "ok"]
    frame = world.render()
    (box_id,) = [i for i, n in frame.labels.items() if n == "paper_box"]
    pts = frame.point_cloud()[(frame.segmentation[frame.depth > 0] == box_id)]
    lo, hi = world.object_aabb("paper_box")
    assert len(pts) > 100
    assert np.all(pts >= lo - 0.005) and np.all(pts <= hi + 0.005)


def test_objects_rest_and_fall_under_gravity(world):
    task = get_task("place_box")
    world.reset(task)
    truth = world.true_state().atoms
    for atom in task.init.atoms:
        if atom.predicate in ("on", "in"):
            assert atom in truth, atom
    adr = world._built.free_qpos["paper_box"]
    world._built.data.qpos[adr + 2] += 0.3  # lift it above the wooden table and let go
    world._settle(1.0)
    assert Atom("on", ("paper_box", "wooden_table")) in world.true_state().atoms
    assert world.object_aabb("paper_box")[0][2] == pytest.approx(0.75, abs=0.01)


def test_move_and_scan(world):
    obs, res = run(
        world,
        "place_box",
        "(move paper_box)",
        "(move paper_box)",
        "(scan paper_box)",
        "(scan paper_box)",
        "(scan book)",
    )
    assert codes(res) == ["ok", "already_there", "ok", "already_seen", "too_far"]
    assert res[0].durations["navigation"] > 2.0
    assert percept(obs, "(at paper_box)").value
    assert percept(obs, "(detected paper_box)").value
    assert percept(obs, "(reachable paper_box)").value
    assert not percept(obs, "(at black_table)").value
    assert res[4].reason == "too_far: the robot is not at book"


def test_scan_does_not_see_into_a_closed_drawer(world):
    obs, res = run(world, "take_pillbox", "(move drawer)", "(scan drawer)", "(scan pill_box)")
    assert codes(res) == ["ok", "ok", "not_seen"]
    # graspable says what grasp sampling will report once it is in view (the domain's rule)
    assert percept(obs, "(graspable pill_box)").value
    assert world.privileged()["pixels"] < 30


def test_a_grasp_never_holds_at_a_distance(world):
    from ialp.sim import skills

    run(world, "place_box", "(move paper_box)", "(scan paper_box)")
    assert not skills._encloses(world, "right", "paper_box")  # the hand is tucked
    _, res = run(world, "place_box", "(move paper_box)", "(scan paper_box)", "(grasp paper_box)")
    assert res[2].ok and skills._encloses(world, "right", "paper_box")
    assert world.privileged()["hand_links_touching"] >= 2


def test_grasp_needs_to_be_near_and_to_have_seen(world):
    _, res = run(
        world,
        "place_box",
        "(grasp paper_box)",
        "(move paper_box)",
        "(grasp paper_box)",
        "(scan paper_box)",
        "(grasp paper_box)",
        "(grasp paper_box)",
    )
    assert codes(res) == ["too_far", "ok", "not_seen", "ok", "ok", "gripper_full"]
    truth = world.true_state().atoms
    assert Atom("holding", ("paper_box",)) in truth
    assert Atom("on", ("paper_box", "wooden_table")) not in truth
    # held: it rides with the hand, above the table
    assert world.object_aabb("paper_box")[0][2] > 0.8


def test_grasp_of_furniture_and_of_a_box_out_of_reach(world):
    task = get_task("place_box")
    world.reset(task)
    res = world.execute(parse_action("(move paper_box)", task.domain, task.objects))
    world.execute(parse_action("(scan paper_box)", task.domain, task.objects))
    assert res.ok
    # slide the box to the far side of the table (ground truth, for the test only)
    adr = world._built.free_qpos["paper_box"]
    world._built.data.qpos[adr : adr + 2] = (2.6, 1.75)
    world._settle(0.2)
    r = world.execute(parse_action("(grasp paper_box)", task.domain, task.objects))
    assert r.failure == "not_in_reach"
    from ialp.pddl.model import GroundAction

    r = world.execute(GroundAction("grasp", ("wooden_table",)))
    assert r.failure == "not_graspable"


def test_an_injected_slip_looks_like_a_slip(world):
    obs, res = run(
        world,
        "place_box",
        "(move paper_box)",
        "(scan paper_box)",
        "(grasp paper_box)",
        noise=True,
        slip=1.0,
    )
    assert codes(res) == ["ok", "ok", "grasp_slipped"]
    assert res[2].reason == "grasp_slipped: the gripper closed but paper box slipped out"
    assert world.privileged()["injected"] == "slip"
    assert not percept(obs, "(holding paper_box)").value
    assert Atom("holding", ("paper_box",)) not in world.true_state().atoms


def test_per_skill_faults_are_sensed_failures(world):
    obs, res = run(
        world,
        "place_box",
        "(move paper_box)",
        noise=True,
        slip=0.0,
        localisation=0.0,
        failures="move=1.0",
    )
    assert codes(res) == ["blocked"]
    assert res[0].durations["navigation"] > 0.5  # it drove halfway
    assert world.privileged()["injected"] == "interrupted move"
    assert not percept(obs, "(at paper_box)").value
    assert obs.robot_pose[:2] != pytest.approx(load_start()[:2])
    with pytest.raises(ConfigError, match="'gasp' is not a skill; did you mean 'grasp'"):
        SimConfig(failures="gasp=0.2")
    with pytest.raises(ConfigError, match="not a probability"):
        SimConfig(failures="grasp=2")


def test_localisation_error_stays_out_of_the_observation(world):
    obs, res = run(world, "place_box", "(move paper_box)", noise=True, slip=0.0, seed=3)
    assert res[0].ok
    err = world.privileged()["localisation_error"]
    assert max(abs(e) for e in err[:2]) > 0.0
    believed = np.array(obs.robot_pose)
    true = np.array(world.privileged()["true_base"])
    assert np.allclose(true - believed, err, atol=2e-3)


def test_place_and_its_failures(world):
    _, res = run(
        world,
        "place_box",
        "(place paper_box black_table)",
        "(move paper_box)",
        "(scan paper_box)",
        "(grasp paper_box)",
        "(move black_table)",
        "(place paper_box black_table)",
        "(scan black_table)",
        "(place paper_box black_table)",
        "(place paper_box black_table)",
    )
    assert codes(res) == [
        "gripper_empty",
        "ok",
        "ok",
        "ok",
        "ok",
        "not_seen",
        "ok",
        "ok",
        "gripper_empty",
    ]
    truth = world.true_state().atoms
    assert Atom("on", ("paper_box", "black_table")) in truth
    lo, _ = world.object_aabb("paper_box")
    assert lo[2] == pytest.approx(0.75, abs=0.01)  # at rest on the top, upright


def test_a_surface_without_room_is_refused():
    from ialp.pddl.model import GroundAction

    w = SimWorld(SimConfig(perception="privileged"))
    try:
        run(
            w,
            "place_box",
            "(move paper_box)",
            "(scan paper_box)",
            "(grasp paper_box)",
            "(move door)",
            "(scan door)",
        )
        r = w.execute(GroundAction("place", ("paper_box", "door")))
        assert r.failure == "no_free_surface" and r.about == ("door",)
    finally:
        w.close()


def test_the_drawer_slides_and_carries_the_pill_box(world):
    obs, res = run(
        world, "take_pillbox", "(move drawer)", "(scan drawer)", "(pull drawer)", "(pull drawer)"
    )
    assert codes(res) == ["ok", "ok", "ok", "already_open"]
    truth = world.true_state().atoms
    assert Atom("opened", ("drawer",)) in truth
    assert Atom("in", ("pill_box", "drawer")) in truth
    assert percept(obs, "(opened drawer)").value
    assert percept(obs, "(graspable pill_box)").value
    task = get_task("take_pillbox")
    r = world.execute(parse_action("(push drawer)", task.domain, task.objects))
    assert r.ok and Atom("opened", ("drawer",)) not in world.true_state().atoms
    r = world.execute(parse_action("(push drawer)", task.domain, task.objects))
    assert r.failure == "already_closed"


def test_the_door_turns(world):
    _, res = run(world, "take_jacket", "(move door)", "(scan door)", "(rotate door)")
    assert codes(res) == ["ok", "ok", "ok"]
    assert Atom("opened", ("door",)) in world.true_state().atoms
    assert world.privileged()["joint"] > world._built.scene.object("door").articulation.open_at


def test_reach_and_adjust(world):
    obs, res = run(world, "lift_bucket", "(move blue_bucket)", "(scan blue_bucket)")
    assert codes(res) == ["ok", "ok"]
    assert not percept(obs, "(reachable blue_bucket)").value  # too far for both hands
    task = get_task("lift_bucket")
    r = world.execute(parse_action("(adjust blue_bucket)", task.domain, task.objects))
    obs = world.observe()
    assert r.ok and percept(obs, "(reachable blue_bucket)").value
    _, res = run(world, "insert_book", "(move book)", "(scan book)", "(reach book)")
    assert codes(res) == ["ok", "ok", "ok"]


def test_a_heavy_object_needs_both_arms():
    w = SimWorld(SimConfig(robot="tiago", perception="privileged"))
    try:
        obs, res = run(
            w,
            "lift_bucket",
            "(move blue_bucket)",
            "(scan blue_bucket)",
            "(adjust blue_bucket)",
            "(grasp blue_bucket)",
        )
        assert codes(res) == ["ok", "ok", "ok", "not_graspable"]
        assert not percept(obs, "(graspable blue_bucket)").value
        assert "gripper_left_closed" not in obs.proprioception
    finally:
        w.close()


def test_options_and_task_checks():
    w = SimWorld()
    with pytest.raises(ConfigError, match=r"unknown option.*nois.*accepted: scene, robot"):
        w.reset(get_task("place_box"), options={"nois": True})
    with pytest.raises(ConfigError, match=r"noise=.*must be a bool"):
        w.reset(get_task("place_box"), options={"noise": "maybe"})
    with pytest.raises(ConfigError, match="camera size"):
        SimConfig(width=4)
    with pytest.raises(ConfigError, match="call reset"):
        w.observe()
