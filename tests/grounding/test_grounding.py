"""Map perception on synthetic frames: the voxel map, sim-label recognition with misses and
confusions, open-vocabulary lookup, the occupancy grid and A*, and bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ialp.errors import ConfigError
from ialp.grounding import (
    Detection,
    Lookup,
    MapPerception,
    Occupancy,
    SimLabelRecognizer,
    VoxelMap,
)
from ialp.observation import CameraFrame

W, H = 160, 120
F = 100.0


def frame_looking_down(height: float = 2.0, *, box: bool = True, pose_nan: bool = False):
    """A camera ``height`` m above the floor looking straight down at the origin; a 0.4 m box
    of height 0.5 at (0.3, 0) labelled 'red box' (id 1), the floor labelled 'floor' (id 2)."""
    v, u = np.mgrid[0:H, 0:W]
    x = (u + 0.5 - W / 2) / F  # per metre of depth
    y = (v + 0.5 - H / 2) / F
    depth = np.full((H, W), height, np.float32)
    seg = np.full((H, W), 2, np.int32)
    if box:
        # optical frame looking down: +x right = world +x, +y down = world -y
        wx, wy = x * (height - 0.5), -y * (height - 0.5)
        on_box = (np.abs(wx - 0.3) <= 0.2) & (np.abs(wy) <= 0.2)
        depth[on_box] = height - 0.5
        seg[on_box] = 1
    # camera at (0, 0, height), optical z down: rotation 180° about x (qw=0, qx=1)
    pose = (0.0, 0.0, height, 0.0, 1.0, 0.0, 0.0)
    if pose_nan:
        pose = (float("nan"), *pose[1:])
    return CameraFrame(
        name="test",
        depth=depth,
        segmentation=seg,
        labels={1: "red_box", 2: "floor"},
        intrinsics=(F, F, W / 2, H / 2),
        pose=pose,
    )


def test_back_projection_and_voxels():
    f = frame_looking_down()
    pts = f.point_cloud()
    on_box = pts[f.segmentation[f.depth > 0] == 1]
    assert np.allclose(on_box[:, 2], 0.5, atol=1e-5)
    assert on_box[:, 0].min() >= 0.1 - 0.01 and on_box[:, 0].max() <= 0.5 + 0.01
    vm = VoxelMap(size=0.05, stride=1)
    dets = SimLabelRecognizer().detect(f)
    assert {d.key for d in dets} == {"red_box", "floor"}
    n = vm.integrate(f, dets)
    assert n == W * H and len(vm) > 100
    box = vm.instances["red_box"]
    c = box.centroid(vm.size)
    assert c == pytest.approx([0.3, 0.0, 0.525], abs=0.03)
    vm.integrate(f, dets)  # a second view: hits add up, voxels do not multiply
    assert vm.frames == 2 and box.views == 2 and len(vm) == len(set(vm.keys.tolist()))


def test_memory_is_bounded():
    vm = VoxelMap(size=0.02, stride=1, max_voxels=500)
    f = frame_looking_down()
    vm.integrate(f, SimLabelRecognizer().detect(f))
    assert len(vm) == 500
    kept = set(vm.keys.tolist())
    for inst in vm.instances.values():
        assert set(inst.voxels) <= kept


def test_bad_frames_are_left_out_with_a_reason():
    vm = VoxelMap()
    empty = frame_looking_down()
    empty = CameraFrame(
        "test", depth=np.zeros((H, W), np.float32), intrinsics=empty.intrinsics, pose=empty.pose
    )
    assert vm.integrate(empty) == 0
    assert vm.integrate(frame_looking_down(pose_nan=True)) == 0
    assert vm.integrate(CameraFrame("rgb-only")) == 0
    assert len(vm) == 0 and len(vm.rejected) == 3
    assert "no depth within" in vm.rejected[0] and "not finite" in vm.rejected[1]
    with pytest.raises(ConfigError, match="voxel size"):
        VoxelMap(size=0.0)


def test_recognition_misses_and_confusions_are_seeded():
    f = frame_looking_down()
    assert SimLabelRecognizer(miss_rate=1.0).detect(f) == []
    conf = SimLabelRecognizer(confusion_rate=1.0, seed=3).detect(f)
    assert {d.description for d in conf} == {"floor", "red box"}  # each took the other's name
    assert all(d.score < 1.0 for d in conf) and all(d.source == "sim-labels" for d in conf)
    a = [d.key for d in SimLabelRecognizer(miss_rate=0.5, seed=7).detect(f)]
    b = [d.key for d in SimLabelRecognizer(miss_rate=0.5, seed=7).detect(f)]
    assert a == b
    with pytest.raises(ConfigError, match="miss_rate"):
        SimLabelRecognizer(miss_rate=1.5)


def test_lookup_by_words_and_by_relation():
    vm = VoxelMap(size=0.05, stride=1)
    f = frame_looking_down()
    vm.integrate(f, SimLabelRecognizer().detect(f))
    lk = Lookup(vm)
    assert lk.find("the red box").instance.key == "red_box"
    assert lk.find("a green teapot") is None
    near = lk.find("the red box near the floor")
    assert near is not None and near.instance.key == "red_box" and near.score == 1.0


def test_lookup_by_embedding_similarity():
    table = {"red box": [1.0, 0.0], "floor": [0.0, 1.0], "crimson crate": [0.9, 0.1]}

    def embed(texts):
        return np.array([table.get(t, [0.5, 0.5]) for t in texts])

    vm = VoxelMap(size=0.05, stride=1)
    f = frame_looking_down()
    vm.integrate(f, SimLabelRecognizer(embed=embed).detect(f))
    m = Lookup(vm, embed).find("crimson crate")
    assert m is not None and m.instance.key == "red_box" and m.score > 0.9


def _room_map():
    vm = VoxelMap(size=0.05, stride=1)
    # floor seen everywhere in [-2, 2]^2, a wall across x = 0 from y = -2 to 1
    xs = np.arange(-2.0, 2.0, 0.05) + 0.025
    fx, fy = np.meshgrid(xs, xs, indexing="ij")
    floor = np.stack([fx.ravel(), fy.ravel(), np.zeros(fx.size)], 1)
    wall = np.array([[0.025, y, z] for y in xs if y < 1.0 for z in (0.3, 0.6, 0.9)])
    from ialp.grounding.voxels import _pack

    vm._add(_pack(floor, 0.05), np.full(len(floor), 3.0))
    vm._add(_pack(wall, 0.05), np.full(len(wall), 3.0))
    return vm


def test_occupancy_goals_and_astar_round_a_wall():
    occ = Occupancy((-2.0, 2.0, -2.0, 2.0), 0.05, robot_radius=0.3)
    occ.update(_room_map(), traversed=[(-1.0, -1.0)])
    assert occ.occupied[occ.cell_of((0.02, 0.0))]
    assert not occ.free(occ.cell_of((0.2, 0.0)))  # within the base's radius of the wall
    target = np.array([[1.0, -1.0, 0.4]])
    goals = occ.goals(target, standoff=0.6)
    assert goals and abs(goals[0].distance - 0.6) < 0.06
    g = goals[0]
    assert math.isclose(g.yaw, math.atan2(-1.0 - g.y, 1.0 - g.x), abs_tol=1e-6)
    p = occ.plan((-1.0, -1.0), target, standoff=0.6)
    assert p is not None and p.points[0] == (-1.0, -1.0)
    pts = np.asarray(p.points)
    assert pts[:, 1].max() > 1.2  # round the wall's free end
    assert all(occ.free(occ.cell_of(q)) for q in pts[1:])
    assert 3.0 < p.length < 6.0 and len(pts) < 8  # shortcut, not a staircase


def test_unseen_space_is_blocked_when_asked():
    vm = VoxelMap(size=0.05, stride=1)
    occ = Occupancy((-2.0, 2.0, -2.0, 2.0), 0.05, unseen_blocked=True)
    occ.update(vm)
    assert occ.blocked.all()
    occ2 = Occupancy((-2.0, 2.0, -2.0, 2.0), 0.05, unseen_blocked=False)
    occ2.update(vm)
    assert not occ2.blocked.any()


def test_map_perception_predicates_and_their_reasons():
    mp = MapPerception(
        SimLabelRecognizer(), (-2.0, 2.0, -2.0, 2.0), occupancy={"unseen_blocked": False}
    )
    f = frame_looking_down()
    mp.integrate(f, (-1.5, -1.5))
    v = mp.find("red box", (-1.5, -1.5))
    assert v.value and v.evidence["path_m"] > 0 and v.evidence["match"] == 1.0
    no = mp.find("pill box", (-1.5, -1.5))
    assert not no.value and "nothing in the map matches 'pill box'" in no.evidence["reason"]
    assert no.evidence["observed"] is False  # never seen: the augmentation may predict it
    assert mp.at("pill box", (-1.5, -1.5)).evidence["observed"] is False
    assert "observed" not in mp.at("red box", (-1.5, -1.5)).evidence  # seen, and far
    assert mp.at("red box", (0.3, -0.6)).value and not mp.at("red box", (-1.5, -1.5)).value
    assert not mp.detected("red box").value  # no look yet
    mp.integrate(f, (-1.5, -1.5), look=True)
    d = mp.detected("red box")
    assert d.value and d.evidence["pixels"] > 100
    mp.forget_view()
    assert "no look" in mp.detected("red box").evidence["reason"]


def test_detection_is_a_plain_value():
    d = Detection("k", "a thing", np.zeros((4, 4), bool))
    assert d.pixels == 0 and d.score == 1.0
