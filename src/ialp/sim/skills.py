"""The skills of the simulated TIAGo++: one function per action of the room domain.

Each takes the world and the ground action and returns a :class:`~ialp.observation.SkillResult`
or raises ``_SkillFailure`` with a failure code the skill itself senses (no IK solution: the
arm could not reach; a collision on the way: blocked; fingers that close on nothing: the
object slipped). Durations are computed from the motion: path length and turns at the base's
speed, joint travel at the arm's, fixed times for closing the hand and capturing a frame.
Seeded noise (``SimConfig.noise``) adds the faults a real robot has: a grasp that slips, a
base that ends a few centimetres from where it believes it is.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from itertools import pairwise, product
from typing import TYPE_CHECKING, Any

import numpy as np

from ialp.observation import SkillResult
from ialp.pddl.model import GroundAction
from ialp.sim import perception
from ialp.sim.motion import (
    _ARM_TUCK,
    BASE_SPEED,
    GRIPPER_SECONDS,
    HEAD_SPEED,
    INJECTED,
    JOINT_SPEED,
    SCAN_SECONDS,
    TURN_SPEED,
    _Held,
    _SkillFailure,
)

if TYPE_CHECKING:
    from ialp.sim.world import SimWorld

__all__ = ["INJECTED", "SKILLS", "interrupted"]


_PENETRATION = 0.015  # deeper contacts than this between robot and scene are collisions
_HANDLE_LOOK = 1.0  # scan looks at an openable no higher than this (m): where handles are


class _Clock:
    def __init__(self) -> None:
        self.d: dict[str, float] = {}

    def add(self, phase: str, s: float) -> None:
        self.d[phase] = self.d.get(phase, 0.0) + float(s)


def _fail(
    code: str, action: GroundAction, why: str, clock: _Clock, about: int = 0
) -> _SkillFailure:
    return _SkillFailure(code, action.args[about : about + 1], why, clock.d)


def _arm_q(w: SimWorld, arm: str) -> np.ndarray:
    j = w._robot.joints
    return np.array([j["torso_lift_joint"], *(j[n] for n in w._spec.arm_joints(arm))])


def _set_arm(w: SimWorld, arm: str, q: np.ndarray) -> None:
    j = w._robot.joints
    j["torso_lift_joint"] = float(q[0])
    for n, v in zip(w._spec.arm_joints(arm), q[1:], strict=True):
        j[n] = float(v)


def _collisions(w: SimWorld, allowed: set[str]) -> list[tuple[str, float]]:
    """Robot-scene contacts deeper than the tolerance, except with ``allowed`` objects."""
    b = w._built
    d = b.data
    out = []
    held = w._held.obj if w._held is not None else None
    for i in range(d.ncon):
        c = d.contact[i]
        b1, b2 = int(b.model.geom_bodyid[c.geom1]), int(b.model.geom_bodyid[c.geom2])
        r1, r2 = b1 in b.robot_bodies, b2 in b.robot_bodies
        if r1 == r2:
            if not r1 and held is not None:  # the held object against the scene
                o1, o2 = b.object_of_body.get(b1), b.object_of_body.get(b2)
                if held in (o1, o2):
                    other = o2 if o1 == held else o1
                    if (
                        other
                        and other not in allowed
                        and other != "floor"
                        and -c.dist > _PENETRATION
                    ):
                        out.append((other, -c.dist))
            continue
        other = b.object_of_body.get(b2 if r1 else b1)
        if other is None or other in allowed or other == "floor" or other == held:
            continue
        if -c.dist > _PENETRATION:
            out.append((other, float(-c.dist)))
    return out


def _move_arm(
    w: SimWorld,
    arm: str,
    target: np.ndarray,
    allowed: set[str],
    clock: _Clock,
    action: GroundAction,
    steps: int = 8,
    check: bool = True,
) -> None:
    """Interpolate the torso and ``arm`` to ``target``, checking collisions at each waypoint;
    on a collision the arm stays at the last free waypoint and the skill fails (blocked)."""
    q0 = _arm_q(w, arm)
    travel = float(np.max(np.abs(target - q0)))
    last = q0
    for k in range(1, steps + 1):
        q = q0 + (target - q0) * k / steps
        _set_arm(w, arm, q)
        w._apply_robot()
        hits = _collisions(w, allowed) if check else []
        if hits:
            _set_arm(w, arm, last)
            w._apply_robot()
            clock.add("manipulation", travel * k / steps / JOINT_SPEED)
            w._private["collision"] = hits[:3]
            raise _fail("blocked", action, f"arm {arm} hit {hits[0][0]}", clock)
        last = q
    clock.add("manipulation", travel / JOINT_SPEED)


def _tuck(w: SimWorld, arm: str, clock: _Clock, action: GroundAction) -> None:
    q = np.array([w._robot.joints["torso_lift_joint"], *_ARM_TUCK])
    _move_arm(w, arm, q, set(), clock, action, check=False)  # unchecked: never raises


def _hand_contacts(w: SimWorld, obj: str, arm: str) -> set[int]:
    b = w._built
    geoms = set(b.object_geoms(obj))
    hand = b.hand_bodies.get(arm, set())
    touched = set()
    for i in range(b.data.ncon):
        c = b.data.contact[i]
        g1, g2 = int(c.geom1), int(c.geom2)
        for g, other in ((g1, g2), (g2, g1)):
            if g in geoms and int(b.model.geom_bodyid[other]) in hand:
                touched.add(int(b.model.geom_bodyid[other]))
    return touched


def _encloses(w: SimWorld, arm: str, obj: str, margin: float = 0.03) -> bool:
    """The hand's grasping point lies on or in the object (never a grasp at a distance)."""
    lo, hi = w.object_aabb(obj)
    p = w._hand_T(arm)[:3, 3]
    return bool(np.all(p >= lo - margin) and np.all(p <= hi + margin))


def _close_hand(w: SimWorld, arm: str, clock: _Clock, to: float = 1.0) -> None:
    w._closure[arm] = to
    w._apply_robot()
    clock.add("manipulation", GRIPPER_SECONDS)


def _open_hand(w: SimWorld, arm: str, clock: _Clock) -> None:
    w._closure[arm] = 0.0
    w._apply_robot()
    clock.add("manipulation", GRIPPER_SECONDS * 0.6)


def _look_at(w: SimWorld, p: np.ndarray, clock: _Clock) -> None:
    local = w.base_frame_point(p)
    head = np.array([0.18, 0.0, 1.1 + w._robot.joints["torso_lift_joint"]])
    v = local - head
    pan = float(np.clip(math.atan2(v[1], v[0]), -1.3, 1.3))
    tilt = float(np.clip(math.atan2(v[2], math.hypot(v[0], v[1])), -1.0, 0.75))
    j = w._robot.joints
    travel = max(abs(pan - j["head_1_joint"]), abs(tilt - j["head_2_joint"]))
    j["head_1_joint"], j["head_2_joint"] = pan, tilt
    w._apply_robot()
    clock.add("perception", travel / HEAD_SPEED)


def _drive(w: SimWorld, pose: np.ndarray, clock: _Clock, action: GroundAction, target: str) -> None:
    start = w._true_base()
    if w.mapper is not None:  # the robot's own plan, checked against the room as it is
        pts = _map_path(w, pose, target, clock, action)
    else:
        path = w._grid.path(tuple(start[:2]), tuple(pose[:2]))
        if path is None:
            raise _fail("no_path", action, f"no path from {start[:2]} to {pose[:2]}", clock)
        pts = np.asarray(path.points)
    turn = 0.0
    heading = start[2]
    for a, b in pairwise(pts):
        if np.linalg.norm(b - a) < 1e-6:
            continue
        h = math.atan2(b[1] - a[1], b[0] - a[0])
        turn += abs(_wrap(h - heading))
        heading = h
    turn += abs(_wrap(pose[2] - heading))
    length = float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum()) if len(pts) > 1 else 0.0
    clock.add("navigation", length / BASE_SPEED + turn / TURN_SPEED)
    w.path_log.extend((float(x), float(y)) for x, y in pts[1:])
    w._robot.base = np.array(pose, float)
    if w.config.noise and w.config.localisation > 0:
        err = w._rng.normal(0.0, w.config.localisation, 2)
        yaw_err = w._rng.normal(0.0, math.radians(2.0) * w.config.localisation / 0.03)
        w._base_error = np.array([err[0], err[1], yaw_err])
        w._private["localisation_error"] = [round(float(v), 3) for v in w._base_error]
    else:
        w._base_error = np.zeros(3)
    w._apply_robot()
    w._grid.invalidate()


def _map_path(
    w: SimWorld, pose: np.ndarray, target: str, clock: _Clock, action: GroundAction
) -> np.ndarray:
    """The waypoints of the robot's A* plan to ``pose``; where a segment would run into
    something the map missed, the base stops before it and the drive fails (blocked)."""
    plan = None
    for standoff in (w.standoff_for(target), (0.45, -0.12)):
        p = w.map_plan(target, standoff)
        if p is not None and math.hypot(p.goal.x - pose[0], p.goal.y - pose[1]) < 1e-6:
            plan = p
            break
    if plan is None:
        occ = w.mapper._grid()
        found = occ.astar(tuple(w._robot.base[:2]), tuple(pose[:2]))
        if found is None:
            raise _fail("no_path", action, "no path on the robot's map", clock)
        pts = np.array([w._robot.base[:2], *[occ.center(c) for c in found[0][1:-1]], pose[:2]])
    else:
        pts = np.asarray(plan.points, float)
    truth = w.collision_grid()
    for k, (a, b) in enumerate(pairwise(pts)):
        if not truth.segment_free(tuple(a), tuple(b)):
            stop = pts[: k + 1]
            heading = math.atan2(b[1] - a[1], b[0] - a[0])
            w._private["collision_ahead"] = [round(float(v), 2) for v in b]
            _drive_kinematic(w, stop, np.array([a[0], a[1], heading]), clock)
            # the base's obstacle sensing: look down along the way and map what is there
            j = w._robot.joints
            saved = (j["head_1_joint"], j["head_2_joint"])
            j["head_1_joint"], j["head_2_joint"] = 0.0, -0.9
            w._apply_robot()
            frame = w.render()
            w.frames_log.append((w._step, "obstacle", frame))
            w.mapper.integrate(frame, w._robot.base)
            j["head_1_joint"], j["head_2_joint"] = saved
            w._apply_robot()
            raise _fail("blocked", action, "the base stopped before an obstacle", clock)
    return pts


def _drive_kinematic(w: SimWorld, pts: np.ndarray, pose: np.ndarray, clock: _Clock) -> None:
    length = float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum()) if len(pts) > 1 else 0.0
    clock.add("navigation", length / BASE_SPEED)
    w.path_log.extend((float(x), float(y)) for x, y in pts[1:])
    w._robot.base = np.array(pose, float)
    w._apply_robot()


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def _require_seen(w: SimWorld, action: GroundAction, obj: str, about: int = 0) -> None:
    """What the skill checks with its own sensors first: the robot stands near ``obj`` (its
    localisation) and has segmented it in the current view (its last scan)."""
    if not w.robot_near(obj):
        raise _fail("too_far", action, f"not near {obj}", _Clock(), about)
    if obj not in w._detected and not (w._held is not None and w._held.obj == obj):
        raise _fail("not_seen", action, f"{obj} not segmented since the last move", _Clock(), about)


# --- the skills -------------------------------------------------------------------------------
def move(w: SimWorld, action: GroundAction) -> SkillResult:
    (target,) = action.args
    clock = _Clock()
    if w.robot_near(target):
        raise _fail("already_there", action, f"already near {target}", clock)
    for arm in w._spec.arms:
        if w._held is None or arm not in w._held.arms:
            _tuck(w, arm, clock, action)
    poses = w.approach_poses(target)
    if not poses:
        raise _fail("no_path", action, f"no free base pose faces {target}", clock)
    _drive(w, poses[0], clock, action, target)
    w._detected.clear()
    if w.mapper is not None:
        w.mapper.forget_view()
    j = w._robot.joints
    j["head_1_joint"], j["head_2_joint"] = 0.0, -0.3
    w._apply_robot()
    w._visited.append(target)
    return SkillResult(action, True, durations=clock.d)


def scan(w: SimWorld, action: GroundAction) -> SkillResult:
    (target,) = action.args
    clock = _Clock()
    if target in w._detected:
        raise _fail("already_seen", action, f"{target} is segmented already", clock)
    if not w.robot_near(target):
        raise _fail("too_far", action, f"not near {target}", clock)
    if w.mapper is not None:
        return _scan_with_map(w, action, target, clock)
    lo, hi = w.object_aabb(target)
    _look_at(w, (lo + hi) / 2, clock)
    frame = w.render()
    w.frames_log.append((w._step, f"scan {target}", frame))
    clock.add("perception", SCAN_SECONDS)
    ids = [i for i, n in frame.labels.items() if n == target]
    pixels = int(np.isin(frame.segmentation, ids).sum()) if ids else 0
    w._private["pixels"] = pixels
    if pixels < 30:
        raise _fail("not_seen", action, f"{pixels} pixels of {target}", clock)
    w._detected.add(target)
    return SkillResult(action, True, durations=clock.d)


def _scan_with_map(w: SimWorld, action: GroundAction, target: str, clock: _Clock) -> SkillResult:
    """Look where the robot's map has ``target`` (where the head already looks, if the map
    has it nowhere) and segment the frame."""
    m = w.mapper.match(target)
    centre = None if m is None else m.instance.centroid(w.mapper.map.size)
    if centre is not None and w._kind(target) == "openable":
        # it opens by its handle, which the hand reaches at hand height: look there (what
        # the map has of a door may be its top, and the handle then falls out of view)
        centre = np.array([centre[0], centre[1], min(float(centre[2]), _HANDLE_LOOK)])
    if centre is not None:
        _look_at(w, centre, clock)
    frame = w.render()
    w.frames_log.append((w._step, f"scan {target}", frame))
    clock.add("perception", SCAN_SECONDS)
    w.mapper.integrate(frame, w._robot.base, look=True)
    v = w.mapper.detected(target)
    w._private["scan"] = dict(v.evidence)
    if not v.value:
        raise _fail("not_seen", action, f"no mask of {target} in view", clock)
    w._detected.add(target)
    return SkillResult(action, True, durations=clock.d)


def grasp(w: SimWorld, action: GroundAction) -> SkillResult:
    (obj,) = action.args
    clock = _Clock()
    so = w._built.scene.object(obj)
    if w._held is not None:
        raise _fail("gripper_full", action, f"holding {w._held.obj}", clock)
    if not so.free:
        raise _fail("not_graspable", action, f"{obj} is not a loose object", clock)
    _require_seen(w, action, obj)
    if perception.enclosed_in_closed(w, obj):
        raise _fail("not_seen", action, f"{obj} is inside a closed drawer", clock)
    if so.type == "heavy":
        return _grasp_two(w, action, obj, clock)
    tried = 0
    for arm, p, a in _grasp_plans(w, action, obj, clock):
        pre = p - 0.12 * a
        ik_pre = w.ik(arm, pre, a)
        ik_at = w.ik(arm, p, a)
        if not (ik_pre.ok and ik_at.ok):
            continue
        tried += 1
        try:
            _move_arm(w, arm, ik_pre.q, {obj}, clock, action)
            support = so.on or so.inside
            allowed = {obj} | ({support} if support else set()) | _resting_on(w, obj)
            _move_arm(w, arm, ik_at.q, allowed, clock, action, steps=5)
        except _SkillFailure:
            _tuck(w, arm, clock, action)
            continue
        _close_hand(w, arm, clock)
        touched = _hand_contacts(w, obj, arm)
        w._private["hand_links_touching"] = len(touched)
        if len(touched) < 2 or not _encloses(w, arm, obj):
            _open_hand(w, arm, clock)
            _move_arm(w, arm, ik_pre.q, {obj}, clock, action, check=False)
            _tuck(w, arm, clock, action)
            continue
        hand = w._hand_T(arm)
        rot = w.hand_rotation_base(arm)
        w._held = _Held(obj, (arm,), np.linalg.inv(hand) @ w.object_T(obj), {arm: rot})
        lift = w.ik(arm, p + np.array([0, 0, 0.08]), a, rotation=rot)
        if lift.ok:
            _move_arm(w, arm, lift.q, {obj}, clock, action, check=False)
        if w.config.noise and w._rng.random() < w.config.slip:
            w._held = None
            _open_hand(w, arm, clock)
            w._settle(w.config.settle_seconds)
            w._private["injected"] = "slip"
            _tuck(w, arm, clock, action)
            w._rasterise(w._grid)
            raise _fail("grasp_slipped", action, "injected slip", clock)
        _carry(w, arm, clock, action)
        w._rasterise(w._grid)
        _picked(w, obj)
        return SkillResult(action, True, durations=clock.d)
    if tried:
        raise _fail("grasp_slipped", action, "the hand closed without holding", clock)
    raise _fail("not_in_reach", action, "no IK solution for any grasp", clock)


def _grasp_plans(
    w: SimWorld, action: GroundAction, obj: str, clock: _Clock
) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """The hand poses the grasp tries, in order: with map perception the grasps ``graspable``
    sampled on the object's cloud, the one ``reachable`` chose first; else the stand-in's."""
    if w.manip is not None:
        res = w.manip.grasps(obj, w._robot.base)
        if not res.grasps:
            why = res.reason or "no grasp survives on its cloud"
            raise _fail("not_graspable", action, why, clock)
        w._private["grasps"] = len(res.grasps)
        return [
            (ch.arms[0], np.asarray(ch.positions[0]), np.asarray(ch.approaches[0]))
            for ch in w.manip.ordered_choices(obj, w._robot.base, every=True)[:8]
        ]
    if not perception.fits_hand(w, obj):
        raise _fail("not_graspable", action, f"{obj} is wider than the hand", clock)
    return [
        (arm, p, a) for arm in w._spec.arms for p, a in perception.grasp_candidates(w, obj, arm)
    ]


def _picked(w: SimWorld, obj: str) -> None:
    """Manipulation perception learns what the hand holds (its size from its cloud, measured
    before the points leave the map) and stops mapping it."""
    if w.manip is None:
        return
    pts, _scene, key = w.manip.cloud(obj)
    size = None
    if len(pts) >= 10:
        ext = pts.max(0) - pts.min(0)
        size = (float(max(ext[0], ext[1])) / 2 + 0.005, float(ext[2]) + 0.01)
    w.manip.picked(obj, size)
    if key is not None:
        w.mapper.skip = (key,)


def _released(w: SimWorld) -> None:
    if w.manip is not None:
        w.manip.released()
        w.mapper.skip = ()


def _resting_on(w: SimWorld, obj: str) -> set[str]:
    return {
        o.name for o in w._built.scene.objects if o.takes_objects and w._rests(obj, o.name, "on")
    }


def _carry(w: SimWorld, arm: str, clock: _Clock, action: GroundAction) -> None:
    """Bring the held object close to the body for driving."""
    p = w._base_T() @ np.array([0.5, -0.25 if arm == "right" else 0.25, 0.95, 1.0])
    x = w._hand_T(arm)[:3, 0]
    rot = w._held.hand_rot.get(arm) if w._held is not None else None
    r = w.ik(arm, p[:3], x, rotation=rot)
    if r.ok:
        _move_arm(w, arm, r.q, set(), clock, action, check=False)


def _grasp_two(w: SimWorld, action: GroundAction, obj: str, clock: _Clock) -> SkillResult:
    if len(w._spec.arms) < 2:
        raise _fail("not_graspable", action, "a heavy object needs two arms", clock)
    sols = _two_hand_plan(w, obj) if w.manip is not None else w.two_hand_solutions(obj)
    if sols is None:
        raise _fail("not_in_reach", action, "no two-arm IK solution", clock)
    for arm, (pre, _at, _p, _a) in sols.items():
        _move_arm(w, arm, pre, {obj}, clock, action, check=False)
    for arm, (_pre, at, _p, _a) in sols.items():
        _move_arm(w, arm, at, {obj}, clock, action, steps=5, check=False)
        _close_hand(w, arm, clock, to=0.6)
    touching = {arm: len(_hand_contacts(w, obj, arm)) for arm in sols}
    w._private["hand_links_touching"] = touching
    if min(touching.values()) < 1 or not all(_encloses(w, arm, obj) for arm in sols):
        for arm in sols:
            _open_hand(w, arm, clock)
            _tuck(w, arm, clock, action)
        raise _fail("grasp_slipped", action, "a hand does not touch the object", clock)
    first = next(iter(sols))
    rots = {arm: w.hand_rotation_base(arm) for arm in sols}
    w._held = _Held(obj, tuple(sols), np.linalg.inv(w._hand_T(first)) @ w.object_T(obj), rots)
    _raise_both(w, 0.12, clock, action)
    w._rasterise(w._grid)
    _picked(w, obj)
    return SkillResult(action, True, durations=clock.d)


def _two_hand_plan(w: SimWorld, obj: str) -> dict[str, tuple[Any, Any, Any, Any]] | None:
    """Both hands on the two-hand grasps ``graspable`` sampled on the cloud (the one
    ``reachable`` chose first): arm -> (pre-grasp q, grasp q, point, approach)."""
    for ch in w.manip.ordered_choices(obj, w._robot.base, every=True)[:6]:
        out = {}
        for arm, p, a in zip(ch.arms, ch.positions, ch.approaches, strict=True):
            p, a = np.asarray(p), np.asarray(a)
            at = w.ik(arm, p, a)
            pre = w.ik(arm, p - 0.1 * a, a)
            if not (at.ok and pre.ok):
                break
            out[arm] = (pre.q, at.q, p, a)
        if len(out) == len(ch.arms) == 2:
            return out
    return None


def _raise_both(w: SimWorld, dz: float, clock: _Clock, action: GroundAction) -> bool:
    if w._held is None:
        return False
    qs = {}
    for arm in w._held.arms:
        T = w._hand_T(arm)
        r = w.ik(arm, T[:3, 3] + np.array([0, 0, dz]), T[:3, 0], rotation=w._held.hand_rot.get(arm))
        if not r.ok:
            return False
        qs[arm] = r.q
    torso = min(q[0] for q in qs.values())
    for arm, q in qs.items():
        q = q.copy()
        q[0] = torso
        _move_arm(w, arm, q, set(), clock, action, check=False)
    return True


def _put(w: SimWorld, action: GroundAction, sideways: bool) -> SkillResult:
    """Put the held object down; when no spot is within reach, shift the base along its
    heading (closer in 3 cm steps, then back in 5 cm steps, where the base itself fits) and
    try again from there."""
    clock = _Clock()
    start = w._robot.base.copy()
    err = w._base_error.copy()
    last: _SkillFailure | None = None
    for offset in (0.0, 0.03, 0.06, 0.09, -0.05, -0.10, -0.15):
        if offset and not _shift_base(w, start, err, offset, clock):
            continue
        try:
            return _put_once(w, action, sideways, clock)
        except _SkillFailure as f:
            if f.code != "not_in_reach":
                raise
            last = f
    raise last if last is not None else _fail("not_in_reach", action, "no base pose", clock, 1)


def _shift_base(
    w: SimWorld, start: np.ndarray, err: np.ndarray, offset: float, clock: _Clock
) -> bool:
    """Put the base ``offset`` metres along its heading from ``start`` if it fits there."""
    x, y, yaw = start
    true = start + err
    tx, ty = true[0] + offset * math.cos(yaw), true[1] + offset * math.sin(yaw)
    if not w.collision_grid().is_free((tx, ty)):
        return False
    before = w._robot.base.copy()
    w._robot.base = np.array([x + offset * math.cos(yaw), y + offset * math.sin(yaw), yaw])
    w._apply_robot()
    clock.add("navigation", abs(offset - (before[0] - x) * math.cos(yaw)) / BASE_SPEED + 0.5)
    w._private["base_shifted"] = offset
    return True


def _put_once(w: SimWorld, action: GroundAction, sideways: bool, clock: _Clock) -> SkillResult:
    obj, surface = action.args
    if w._held is None or w._held.obj != obj:
        raise _fail("gripper_empty", action, f"not holding {obj}", clock)
    _require_seen(w, action, surface, about=1)
    spots = _put_spots(w, surface, obj)
    if not spots:
        raise _fail("no_free_surface", action, f"no free spot on {surface}", clock, about=1)
    held = w._held
    lo, hi = w.object_aabb(obj)
    first = held.arms[0]
    others = {arm: np.linalg.inv(w._hand_T(first)) @ w._hand_T(arm) for arm in held.arms}
    hand0 = w._hand_T(first)[:3, 3].copy()  # a failed try moves the arm: plan from here
    q_start = {arm: _arm_q(w, arm) for arm in held.arms}
    B = w._base_T()[:3, :3]
    for (spot, _clear), turn in product(spots[:6], (0.0, 0.4, -0.4, 0.8, -0.8)):
        c, s_ = math.cos(turn), math.sin(turn)
        Rz = np.array([[c, -s_, 0.0], [s_, c, 0.0], [0.0, 0.0, 1.0]])
        R1 = B @ Rz @ held.hand_rot.get(first, w.hand_rotation_base(first))
        # where the first hand must be for the object's bottom to sit just above the spot
        bottom = np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, lo[2]])
        off = B @ Rz @ B.T @ (bottom - hand0)
        hand1 = spot + np.array([0.0, 0.0, 0.012]) - off
        plan = {}
        for arm in held.arms:
            T1 = np.eye(4)
            T1[:3, :3], T1[:3, 3] = R1, hand1
            Ta = T1 @ others[arm]
            # one hand keeps its whole orientation (the object stays upright); two hands
            # keep their approach axes only (their common rotation is over-constrained)
            rot = B.T @ Ta[:3, :3] if len(held.arms) == 1 else None
            a = Ta[:3, 0]
            at = w.ik(arm, Ta[:3, 3], a, rotation=rot)
            if sideways:
                back = -np.array([a[0], a[1], 0.0]) / (np.linalg.norm(a[:2]) or 1)
                pre = w.ik(arm, Ta[:3, 3] + 0.12 * back, a, rotation=rot)
            else:
                pre = w.ik(arm, Ta[:3, 3] + np.array([0, 0, 0.08]), a, rotation=rot)
            if not (at.ok and pre.ok):
                break
            plan[arm] = (pre.q, at.q)
        if len(plan) != len(held.arms):
            continue
        try:
            for arm, (pre, _at) in plan.items():
                _move_arm(w, arm, pre, {surface}, clock, action)
            for arm, (_pre, at) in plan.items():
                _move_arm(w, arm, at, {surface}, clock, action, steps=5)
        except _SkillFailure:
            for arm, q in q_start.items():  # back out the way it came, and try another spot
                _set_arm(w, arm, q)
            w._apply_robot()
            continue
        w._held = None
        _released(w)
        for arm in plan:
            _open_hand(w, arm, clock)
        w._settle(0.05)
        for arm, (pre, _at) in plan.items():
            _move_arm(w, arm, pre, set(), clock, action, check=False)
            _tuck(w, arm, clock, action)
        w._settle(w.config.settle_seconds)
        w._rasterise(w._grid)
        if not w._rests(obj, surface, "on"):
            w._private["came_to_rest"] = [round(float(v), 3) for v in w.object_T(obj)[:3, 3]]
            raise _fail("not_placed", action, f"{obj} did not stay on {surface}", clock)
        return SkillResult(action, True, durations=clock.d)
    raise _fail("not_in_reach", action, f"no IK solution to put {obj} on {surface}", clock, about=1)


def _put_spots(w: SimWorld, surface: str, obj: str) -> list[tuple[np.ndarray, float]]:
    """Where to put ``obj`` down on ``surface``, best first: with map perception the release
    point ``placeable`` found on the surface's cloud and the next free places; else the
    stand-in's free spots."""
    if w.manip is None:
        return perception.find_spots(w, surface, obj)
    side = 0.0 if w._holding_heavy() else -0.15
    prefer = (w._base_T() @ np.array([0.55, side, 0.85, 1.0]))[:3]
    res = w.manip.surface(surface, prefer)
    if not res.ok:
        w._private["surface"] = res.reason
        return []
    clear = res.chosen.clearance if res.chosen is not None else 1.0
    pts = res.extra.get("candidates") or [res.release]
    return [(np.asarray(p, float), clear) for p in pts]


def place(w: SimWorld, action: GroundAction) -> SkillResult:
    return _put(w, action, sideways=False)


def insert(w: SimWorld, action: GroundAction) -> SkillResult:
    return _put(w, action, sideways=True)


def lift(w: SimWorld, action: GroundAction) -> SkillResult:
    obj = action.args[0]
    if w._held is not None and w._held.obj == obj and len(w._held.arms) < 2:
        clock = _Clock()
        raise _fail("not_graspable", action, "lift needs the object in both hands", clock)
    return _put(w, action, sideways=False)


_FOLLOW_STEPS = 8  # the joint's travel is followed in this many steps, halved where the arm lags
_MIN_STEP = {"hinge": math.radians(1.0), "slide": 0.005}
_BASE_FOLLOW = 0.3  # how far (m) the base may step after a handle it can no longer reach
_BASE_STEPS = (0.04, 0.08, 0.12)  # the base's steps along the handle's motion (m)


def _handle_path(
    w: SimWorld, obj: str, grip0: np.ndarray, q0: float
) -> Callable[[float], np.ndarray]:
    """Where the grip on ``obj``'s handle goes as its joint turns from ``q0``: along the slide
    axis for a drawer, about the hinge for a door (the furniture's model, not its state)."""
    so = w._built.scene.object(obj)
    if so.articulation is not None and so.articulation.joint == "slide":
        axis = w.front_axis(obj)
        return lambda q: grip0 + (q - q0) * axis
    c = w.object_T(obj)[:3, 3]  # a door's frame sits on its hinge, axis up

    def at(q: float) -> np.ndarray:
        ca, sa = math.cos(q - q0), math.sin(q - q0)
        d = grip0 - c
        return c + np.array([ca * d[0] - sa * d[1], sa * d[0] + ca * d[1], d[2]])

    return at


def _follows(
    w: SimWorld,
    arm: str,
    path: Callable[[float], np.ndarray],
    a: np.ndarray,
    q0: float,
    goal: float,
    q_arm: np.ndarray,
    joint: str,
) -> float:
    """How far along ``path`` (towards ``goal``) the arm, starting at ``q_arm``, can keep
    the grip, by IK alone (the plan, before the hand moves)."""
    saved = _arm_q(w, arm)
    _set_arm(w, arm, q_arm)  # IK starts from the joints the robot has
    try:
        return _walk(q0, goal, joint, lambda q: _ik_keep(w, arm, path(q), a))
    finally:
        _set_arm(w, arm, saved)


def _ik_keep(w: SimWorld, arm: str, p: np.ndarray, a: np.ndarray) -> bool:
    r = w.ik(arm, p, a)
    if r.ok:
        _set_arm(w, arm, r.q)
    return bool(r.ok)


def _walk(q0: float, goal: float, joint: str, step_to: Callable[[float], bool]) -> float:
    """Step a joint from ``q0`` towards ``goal`` while ``step_to(q)`` succeeds: equal steps,
    halved (down to the minimum) where it fails; the joint value reached."""
    full = (goal - q0) / _FOLLOW_STEPS
    least = math.copysign(min(_MIN_STEP[joint], abs(full)), full) if full else 0.0
    reached, step = q0, full
    while abs(goal - reached) > 1e-9 and step:
        q = goal if abs(step) >= abs(goal - reached) else reached + step
        if step_to(q):
            reached = q
            continue
        if abs(step) <= abs(least) * 1.001:
            break
        step = step / 2 if abs(step / 2) >= abs(least) else least
    return reached


def _base_fits(w: SimWorld, base: np.ndarray) -> bool:
    """The base fits at ``base`` (believed pose): on the robot's own map when it has one, and
    where its bumpers would not hit anything (the true obstacles)."""
    true = base + w._base_error
    if not w.collision_grid().is_free((float(true[0]), float(true[1]))):
        return False
    if w.manip is not None and w.manip.free is not None:
        return bool(w.manip.free(np.asarray([base[:2]], float))[0])
    return True


def _step_after(
    w: SimWorld, arm: str, hold: np.ndarray, ahead: np.ndarray, a: np.ndarray, origin: np.ndarray
) -> tuple[np.ndarray, np.ndarray] | None:
    """A base pose a few centimetres along the handle's motion (or beside it) from which the
    hand keeps the grip at ``hold`` and reaches ``ahead``: (base, arm joints), or ``None``."""
    d = np.array([ahead[0] - hold[0], ahead[1] - hold[1]])
    if np.linalg.norm(d) < 1e-6:
        yaw = w._robot.base[2]
        d = np.array([math.cos(yaw), math.sin(yaw)])
    d /= np.linalg.norm(d)
    side = np.array([-d[1], d[0]])
    now = w._robot.base.copy()
    saved = _arm_q(w, arm)
    try:
        for k, lat in product(_BASE_STEPS, (0.0, 0.04, -0.04)):
            base = now.copy()
            base[:2] += k * d + lat * side
            if np.linalg.norm(base[:2] - origin[:2]) > _BASE_FOLLOW or not _base_fits(w, base):
                continue
            w._robot.base = base  # IK from there, starting at the joints the arm has
            _set_arm(w, arm, saved)
            keep = w.ik(arm, hold, a)
            if not keep.ok:
                continue
            _set_arm(w, arm, keep.q)
            if w.ik(arm, ahead, a).ok:
                return base, keep.q
    finally:
        w._robot.base = now
        _set_arm(w, arm, saved)
    return None


def _articulate(w: SimWorld, action: GroundAction, goal: float, *, grip: bool) -> SkillResult:
    """Move a drawer or door joint towards ``goal`` with the hand on its handle, in steps that
    shrink where the arm lags; where the arm can no longer follow, the base steps a few
    centimetres after the handle (where it fits) and the hand goes on; stop where neither can.
    Of the free arms the one whose plan follows the handle furthest is used."""
    (obj,) = action.args
    clock = _Clock()
    so = w._built.scene.object(obj)
    if so.articulation is None:
        raise _fail("not_graspable", action, f"{obj} has no joint", clock)
    if grip and w._held is not None:
        raise _fail("gripper_full", action, f"holding {w._held.obj}", clock)
    arm = next((a for a in w._spec.arms if w._held is None or a not in w._held.arms), None)
    if arm is None:
        raise _fail("gripper_full", action, "no free arm", clock)
    _require_seen(w, action, obj)
    joint = so.articulation.joint
    adr = w._built.joint_qpos[obj]
    q0 = float(w._built.data.qpos[adr])
    front = w.front_axis(obj)
    h = w.handle_point(obj)
    if w.manip is not None:  # where graspable found the handle on the cloud
        found = w.manip.handle(obj, w._robot.base)
        if found is None:
            raise _fail("not_graspable", action, f"no handle found on the cloud of {obj}", clock)
        w._private["handle_error_m"] = round(float(np.linalg.norm(found[0] - h)), 3)
        h = np.asarray(found[0], float)
    a = -front if joint == "slide" else -w.object_T(obj)[:3, 0]
    back = 0.15 if joint == "slide" else 0.08  # a door handle is close
    free = [x for x in w._spec.arms if w._held is None or x not in w._held.arms]
    if w.manip is not None:  # the arm reachable chose first, then any other free arm
        chosen = w.manip.chosen_grasp.get(obj)
        if chosen is not None and chosen.arms[0] in free:
            free = [chosen.arms[0]] + [x for x in free if x != chosen.arms[0]]
    else:
        free = free[:1]
    path = _handle_path(w, obj, h - 0.03 * a, q0)
    plans = []
    for x in free:
        start = w.ik(x, h - 0.03 * a, a)
        pre = w.ik(x, h - back * a, a)
        if start.ok and pre.ok:
            far = _follows(w, x, path, a, q0, goal, start.q, joint) if len(free) > 1 else goal
            plans.append((abs(far - q0), x, start, pre))
            if abs(far - goal) < 1e-9:
                break
    if not plans:
        raise _fail("not_in_reach", action, f"no IK solution to the handle of {obj}", clock)
    _, arm, start, pre = max(plans, key=lambda t: t[0])  # the first of the furthest
    _move_arm(w, arm, pre.q, {obj}, clock, action)
    _move_arm(w, arm, start.q, {obj}, clock, action, steps=4, check=False)
    if grip:
        _close_hand(w, arm, clock, to=0.7)
    inside = [o.name for o in w._built.scene.objects if o.free and w._rests(o.name, obj, "in")]
    origin = w._robot.base.copy()

    def grip_at(q: float) -> np.ndarray:
        """Where the hand holds the handle with the joint at ``q`` (it follows the handle)."""
        old = w._joint_targets[obj]
        w._joint_targets[obj] = q
        w._apply_robot()
        p = w.handle_point(obj) - 0.03 * (a if joint == "slide" else -w.front_axis(obj))
        w._joint_targets[obj] = old
        w._apply_robot()
        return p

    def step_to(q: float) -> bool:
        prev_h = w.handle_point(obj)
        r = w.ik(arm, grip_at(q), a)
        if not r.ok:
            return False
        w._joint_targets[obj] = q
        _set_arm(w, arm, r.q)
        w._apply_robot()
        for o in inside:  # what lies in a drawer rides along
            adr_o = w._built.free_qpos[o]
            w._built.data.qpos[adr_o : adr_o + 3] += w.handle_point(obj) - prev_h
        w._apply_robot()
        return True

    reached = q0
    moved = []
    while True:
        reached = _walk(reached, goal, joint, step_to)
        if abs(goal - reached) < 1e-9 or len(moved) >= 12:
            break
        nxt = reached + (goal - q0) / _FOLLOW_STEPS
        nxt = goal if abs(nxt - q0) > abs(goal - q0) else nxt
        stepped = _step_after(w, arm, grip_at(reached), grip_at(nxt), a, origin)
        if stepped is None:
            break
        base, q_arm = stepped
        d = float(np.linalg.norm(base[:2] - w._robot.base[:2]))
        w._robot.base = base
        _set_arm(w, arm, q_arm)
        w._apply_robot()
        clock.add("navigation", d / BASE_SPEED + 0.5)
        moved.append(round(d, 3))
    if moved:
        w._private["base_followed_m"] = moved
        w._grid.invalidate()
    clock.add("manipulation", abs(reached - q0) / 0.1 + 2.0)
    if grip:
        _open_hand(w, arm, clock)
    hand = w._hand_T(arm)
    away = w.ik(arm, hand[:3, 3] - back * hand[:3, 0], hand[:3, 0]) if moved else pre
    _move_arm(w, arm, away.q if away.ok else pre.q, set(), clock, action, check=False)
    _tuck(w, arm, clock, action)
    w._settle(0.3)
    w._rasterise(w._grid)
    w._private["joint"] = round(reached, 3)
    opened = perception.is_open(w, obj)
    if (goal > q0 and not opened) or (goal <= q0 and abs(reached - goal) > 0.02):
        raise _fail("blocked", action, f"{obj} stopped at {reached:.2f}", clock)
    return SkillResult(action, True, durations=clock.d)


def _open(w: SimWorld, action: GroundAction, joint: str, fraction: float) -> SkillResult:
    """Open a drawer (``slide``) or a door (``hinge``) to ``fraction`` of its range."""
    so = w._built.scene.object(action.args[0])
    if so.articulation is None or so.articulation.joint != joint:
        kind = "drawers" if joint == "slide" else "hinged objects"
        raise _fail("not_graspable", action, f"{action.name} opens {kind}", _Clock())
    if perception.is_open(w, so.name):
        raise _fail("already_open", action, "open", _Clock())
    return _articulate(w, action, so.articulation.range[1] * fraction, grip=True)


def pull(w: SimWorld, action: GroundAction) -> SkillResult:
    return _open(w, action, "slide", 1.0)


def rotate(w: SimWorld, action: GroundAction) -> SkillResult:
    return _open(w, action, "hinge", 0.8)


def push(w: SimWorld, action: GroundAction) -> SkillResult:
    so = w._built.scene.object(action.args[0])
    if so.articulation is None:
        raise _fail("not_graspable", action, "push closes drawers and doors", _Clock())
    if not perception.is_open(w, so.name):
        raise _fail("already_closed", action, "closed", _Clock())
    return _articulate(w, action, so.articulation.range[0], grip=False)


def reach(w: SimWorld, action: GroundAction) -> SkillResult:
    (obj,) = action.args
    clock = _Clock()
    _require_seen(w, action, obj)
    p = w.target_point(obj)
    a = p - np.array([*w._true_base()[:2], p[2]])
    a = a / (np.linalg.norm(a) or 1)
    arm = next((x for x in w._spec.arms if w._held is None or x not in w._held.arms), None)
    if arm is None:
        raise _fail("gripper_full", action, "no free arm", clock)
    r = w.ik(arm, p - 0.02 * a, a)
    if not r.ok:
        raise _fail("not_in_reach", action, "no IK solution", clock)
    _move_arm(w, arm, r.q, {obj}, clock, action)
    _tuck(w, arm, clock, action)
    return SkillResult(action, True, durations=clock.d)


def adjust(w: SimWorld, action: GroundAction) -> SkillResult:
    (obj,) = action.args
    clock = _Clock()
    _require_seen(w, action, obj)
    if w.manip is not None:  # the base pose the inverted reachability map proposes
        proposed = w.manip.propose_base(obj, w._robot.base)
        w._private["proposed_bases"] = len(proposed)
        if not proposed:
            raise _fail("not_in_reach", action, "no base pose reaches it in the map", clock)
        b = proposed[0]
        pose = np.array([b.x, b.y, b.yaw])
        target = w.manip.targets(obj, w._robot.base)
        p = np.asarray(target[0].positions[0]) if target else w.target_point(obj)
        w._private["adjust_to"] = [round(b.x, 2), round(b.y, 2), round(b.yaw, 2)]
    else:
        p = w.target_point(obj)
        poses = w.approach_poses(obj, standoff=(0.45, -0.12))
        if not poses:
            raise _fail("blocked", action, "no closer free base pose", clock)
        pose = poses[0]
    _drive(w, pose, clock, action, obj)
    torso = 0.35 if p[2] > 0.95 else (0.0 if p[2] < 0.5 else 0.2)
    j = w._robot.joints
    clock.add("manipulation", abs(torso - j["torso_lift_joint"]) / 0.05)
    j["torso_lift_joint"] = torso
    _look_at(w, p, clock)
    return SkillResult(action, True, durations=clock.d)


def interrupted(w: SimWorld, action: GroundAction) -> SkillResult:
    """An injected fault: a drive stops halfway along its path; any other skill stops before
    it changes anything. Says only what the skill sensed; the trace's ``privileged`` says it
    was injected."""
    clock = _Clock()
    w._private["injected"] = f"interrupted {action.name}"
    if action.name in ("move", "adjust") and action.args:
        poses = w.approach_poses(action.args[0])
        start = w._true_base()
        path = w._grid.path(tuple(start[:2]), tuple(poses[0][:2])) if poses else None
        if path is not None and len(path.points) > 1:
            pts = np.asarray(path.points)
            seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
            cum = np.concatenate([[0.0], np.cumsum(seg)])
            k = int(np.clip(np.searchsorted(cum, path.length / 2) - 1, 0, len(seg) - 1))
            f = (path.length / 2 - cum[k]) / max(seg[k], 1e-9)
            stop = pts[k] + f * (pts[k + 1] - pts[k])  # halfway along the path
            heading = math.atan2(stop[1] - start[1], stop[0] - start[0])
            _drive(w, np.array([stop[0], stop[1], heading]), clock, action, action.args[0])
            w._detected.clear()
    else:
        clock.add("manipulation", 2.0)
    code = INJECTED.get(action.name, "blocked")
    raise _SkillFailure(code, action.args[:1], "injected", clock.d)


SKILLS: dict[str, Callable[[SimWorld, GroundAction], SkillResult]] = {
    "move": move,
    "scan": scan,
    "grasp": grasp,
    "place": place,
    "insert": insert,
    "lift": lift,
    "pull": pull,
    "push": push,
    "rotate": rotate,
    "reach": reach,
    "adjust": adjust,
}
