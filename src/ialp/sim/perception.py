"""Stand-in perception of the simulated room: the grounding predicates from simulator state.

Until the perception issues compute ``find detected graspable reachable placeable`` from the
head camera's frames, the simulated world reports them from what the simulator knows: object
poses and sizes, the room's grid, Pinocchio inverse kinematics on the true object poses. Each
such fact's source starts with ``privileged:`` and its evidence says ``privileged: true`` and
from what it was computed, so a reader of a trace never takes one for sensing. ``holding`` is
the robot's own gripper (it knows what it closed on) and ``detected`` records what its
``scan`` skill saw in the segmentation of the head camera; both are sensed, not privileged.
``at`` is the base's distance to the object in the map, with the object's position taken
from the simulator: privileged.
"""

from __future__ import annotations

from itertools import product
from typing import TYPE_CHECKING, Any

import numpy as np

from ialp.facts import Fact
from ialp.pddl.logic import Atom

if TYPE_CHECKING:
    from ialp.sim.world import SimWorld
    from ialp.tasks import Task

__all__ = ["AT_DISTANCE", "find_spot", "find_spots", "grasp_candidates", "percepts"]

#: Distance (m) from the base's centre to an object's footprint within which the robot is
#: "at" the object.
AT_DISTANCE = 1.0
HAND_APERTURE = 0.11  # widest object a hey5 hand closes around (m)


def _footprint_distance(world: SimWorld, name: str) -> float:
    lo, hi = world.object_aabb(name)
    base = world._true_base()[:2]
    closest = np.clip(base, lo[:2], hi[:2])
    return float(np.linalg.norm(base - closest))


def near(world: SimWorld, name: str) -> bool:
    if world._held is not None and world._held.obj == name:
        return True
    so = world._built.scene.object(name)
    limit = AT_DISTANCE + (0.3 if so.type == "person" else 0.0)
    return _footprint_distance(world, name) <= limit


def enclosed_in_closed(world: SimWorld, name: str) -> bool:
    """Whether ``name`` lies in a drawer that is shut (nothing sees or grasps it then)."""
    scene = world._built.scene
    for o in scene.objects:
        if o.shape == "drawer" and world._rests(name, o.name, "in"):
            return not is_open(world, o.name)
    return False


def is_open(world: SimWorld, name: str) -> bool:
    so = world._built.scene.object(name)
    if so.articulation is None:
        return False
    q = float(world._built.data.qpos[world._built.joint_qpos[name]])
    return q >= so.articulation.open_at - 1e-6


def grasp_candidates(
    world: SimWorld, name: str, arm: str = "right", base: np.ndarray | None = None
) -> list[tuple[np.ndarray, np.ndarray]]:
    """Grasping-frame positions and approach directions (world) on a loose object: from the
    side, horizontally from the robot, at three heights; and from above."""
    lo, hi = world.object_aabb(name)
    c = (lo + hi) / 2
    base = world._true_base() if base is None else base
    d = c[:2] - base[:2]
    n = np.linalg.norm(d)
    ahead = np.array([d[0] / n, d[1] / n, 0.0]) if n > 1e-6 else np.array([1.0, 0, 0])
    out = []
    half_depth = float(np.abs(ahead[:2]) @ ((hi - lo)[:2] / 2))
    for frac in (0.5, 0.65, 0.35):
        z = lo[2] + frac * (hi[2] - lo[2])
        p = np.array([c[0], c[1], z]) - ahead * max(0.0, half_depth - 0.03)
        out.append((p, ahead))
    out.append((np.array([c[0], c[1], hi[2] - 0.035]), np.array([0.0, 0.0, -1.0])))
    return out


def fits_hand(world: SimWorld, name: str) -> bool:
    """The object's thinnest side fits between the fingers, however it lies."""
    return float(min(world._built.scene.object(name).size)) <= HAND_APERTURE


def reachable(
    world: SimWorld, name: str, base: np.ndarray | None = None
) -> tuple[bool, dict[str, Any]]:
    """An inverse-kinematics solution exists, from the base pose ``base`` (default: where the
    base is), for a grasp or place pose on ``name`` (both hands for a heavy object)."""
    so = world._built.scene.object(name)
    if so.type == "heavy":
        sols = world.two_hand_solutions(name, base=base)
        return sols is not None, {"arms": 2}
    if so.free:
        for arm in world._spec.arms:
            for p, a in grasp_candidates(world, name, arm, base):
                # the grasp skill needs the pre-grasp pose as well as the grasp
                if (
                    world.ik(arm, p, a, base=base).ok
                    and world.ik(arm, p - 0.12 * a, a, base=base).ok
                ):
                    return True, {"arm": arm}
        return False, {}
    p = world.target_point(name, base=base)
    if so.takes_objects:
        p = p + np.array([0, 0, 0.12])
    b = world._true_base() if base is None else base
    a = p - np.array([b[0], b[1], p[2]])
    a = a / (np.linalg.norm(a) or 1)
    for arm in world._spec.arms:
        if world.ik(arm, p, a, base=base).ok:
            return True, {"arm": arm}
    return False, {}


def predicted_reachable(world: SimWorld, name: str) -> tuple[bool, dict[str, Any]]:
    """The reachability map's answer for an object the robot is not near: whether ``name``
    will be reachable from the base pose ``move`` would drive to (cached while the object
    stays where it is)."""
    poses = world.approach_poses(name)
    if not poses:
        return False, {"approach_poses": 0}
    lo, hi = world.object_aabb(name)
    key = (name, tuple(np.round(lo, 2)), tuple(np.round(hi, 2)), tuple(np.round(poses[0], 2)))
    cache = world._reach_cache
    if key not in cache:
        ok, ev = reachable(world, name, base=poses[0])
        cache[key] = (ok, {**ev, "from": "approach pose"})
    return cache[key]


def find_spot(world: SimWorld, surface_of: str, obj: str) -> tuple[np.ndarray, float] | None:
    """The free place for ``obj`` on ``surface_of`` nearest the robot's hand (see
    :func:`find_spots`); ``None`` if nothing is free."""
    spots = find_spots(world, surface_of, obj)
    return spots[0] if spots else None


def find_spots(world: SimWorld, surface_of: str, obj: str) -> list[tuple[np.ndarray, float]]:
    """Free places for ``obj`` on ``surface_of``: (bottom-centre point in the world, clearance
    above), nearest the robot's right hand first."""
    lo, hi = world.object_aabb(obj)
    size = hi - lo
    r = float(max(size[0], size[1])) / 2 + 0.02
    world._true_base()
    others = []
    scene = world._built.scene
    for o in scene.objects:
        if o.free and o.name != obj:
            olo, ohi = world.object_aabb(o.name)
            others.append((olo, ohi))
    for so in scene.objects:  # static clutter on boards (the shelf's books)
        if so.shape == "static_box" and so.name != "floor":
            others.append(world.object_aabb(so.name))
    found: list[tuple[float, np.ndarray, float]] = []
    surfs = world.surfaces_world(surface_of)
    boxes = np.array([[*lo_, *hi_] for lo_, hi_ in others]) if others else np.zeros((0, 6))
    inv = np.linalg.inv(world._base_T())
    side = 0.0 if world._holding_heavy() else -0.15
    for c, rot, half, z in surfs:
        above = [s[3] for s in surfs if s[3] > z + 1e-3]
        clearance = (min(above) - z - 0.02) if above else 1.0
        if clearance < size[2] + 0.03:
            continue
        us = np.arange(-half[0] + r, half[0] - r + 1e-6, 0.04)
        vs = np.arange(-half[1] + r, half[1] - r + 1e-6, 0.04)
        if not len(us) or not len(vs):
            continue
        uu, vv = np.meshgrid(us, vs, indexing="ij")
        local = np.stack([uu.ravel(), vv.ravel(), np.zeros(uu.size)], axis=1)
        pts = c + local @ rot.T
        if len(boxes):
            level = (boxes[:, 2] <= z + size[2] + 0.05) & (boxes[:, 5] >= z - 0.01)
            bx = boxes[level]
            clash = (
                (pts[:, None, 0] + r > bx[None, :, 0])
                & (pts[:, None, 0] - r < bx[None, :, 3])
                & (pts[:, None, 1] + r > bx[None, :, 1])
                & (pts[:, None, 1] - r < bx[None, :, 4])
            ).any(axis=1)
            pts = pts[~clash]
        if not len(pts):
            continue
        inb = pts @ inv[:3, :3].T + inv[:3, 3]
        cost = np.hypot(inb[:, 0] - 0.55, inb[:, 1] - side) + np.abs(pts[:, 2] - 0.85)
        found += [(float(k), p, clearance) for k, p in zip(cost, pts, strict=True)]
    found.sort(key=lambda t: t[0])
    return [(p, c) for _, p, c in found]


def percepts(world: SimWorld, task: Task, *, truth: bool = False) -> list[Fact]:
    """The grounding and sensed percepts of every type-correct atom over the task's objects."""
    domain = task.domain
    pools = domain.objects_by_type(task.objects)
    out: list[Fact] = []
    cache: dict[tuple[str, str], tuple[bool, dict[str, Any]]] = {}
    for pred in (*domain.with_role("grounding"), *domain.with_role("sensed")):
        params = domain.predicates[pred]
        if len(params) != 1:
            continue  # the room's perceived predicates are unary
        for (name,) in product(*(pools.get(p.type, ()) for p in params)):
            if not truth and world.mapper is not None and pred in _MAPPED:
                value, evidence, confidence = _from_map(world, pred, name)
                source = f"perception:{_MAPPED[pred]}+{world.mapper.recognizer.source}"
                out.append(Fact(Atom(pred, (name,)), value, source, evidence, confidence))
                continue
            if not truth and world.manip is not None and pred in _MANIPULATION:
                value, evidence, confidence = _from_manipulation(world, pred, name)
                source = f"perception:{_MANIPULATION[pred]}+{world.mapper.recognizer.source}"
                out.append(Fact(Atom(pred, (name,)), value, source, evidence, confidence))
                continue
            key = (pred, name)
            if key not in cache:
                with world.privileged_only():
                    cache[key] = _evaluate(world, pred, name)
            value, evidence = cache[key]
            role = domain.role(pred)
            mech = role.mechanism or pred
            if pred in ("holding", "detected"):
                source = f"{'world-sensor' if pred == 'holding' else 'perception'}:{mech}"
            else:
                source = f"privileged:{mech}"
                evidence = {"privileged": True, "from": "simulator state", **evidence}
            out.append(Fact(Atom(pred, (name,)), value, source, evidence))
    return out


#: The predicates map perception computes, and the mechanism each fact names.
_MAPPED = {"at": "map-distance", "find": "voxel-map+a*", "detected": "segmentation"}


#: The predicates manipulation perception computes from the clouds and the robot model.
_MANIPULATION = {
    "graspable": "grasp-sampler",
    "reachable": "reachability-map+ik",
    "placeable": "free-surface",
}


def _from_manipulation(world: SimWorld, pred: str, name: str) -> tuple[bool, dict[str, Any], float]:
    """``graspable``/``reachable``/``placeable`` from the robot's clouds, its believed pose
    and its model (no simulator state)."""
    manip = world.manip
    pose = world._robot.base
    if pred == "graspable":
        v = manip.graspable(name, pose)
    elif pred == "reachable":
        v = manip.reachable(name, pose, near=world.robot_near(name))
    else:
        v = manip.placeable(name, pose)
    return v.value, dict(v.evidence), min(1.0, max(0.0, float(v.confidence)))


def _from_map(world: SimWorld, pred: str, name: str) -> tuple[bool, dict[str, Any], float]:
    """``at``/``find``/``detected`` from the robot's own map (no simulator state)."""
    mapper = world.mapper
    pose = world._robot.base  # where the robot believes it is
    if pred == "at":
        if world._held is not None and world._held.obj == name:
            return True, {"held": True}, 1.0
        v = mapper.at(name, pose)
    elif pred == "find":
        plan = world.map_plan(name, world.standoff_for(name))
        v = mapper.find(name, pose, plan=plan)
    else:
        v = mapper.detected(name)
    return v.value, dict(v.evidence), min(1.0, max(0.0, float(v.confidence)))


def _evaluate(world: SimWorld, pred: str, name: str) -> tuple[bool, dict[str, Any]]:
    so = world._built.scene.object(name)
    if pred == "at":
        d = 0.0 if (world._held and world._held.obj == name) else _footprint_distance(world, name)
        return near(world, name), {"distance_m": round(d, 2)}
    if pred == "find":
        if enclosed_in_closed(world, name):  # hidden: nothing to find until it is opened
            return False, {"enclosed": True}
        poses = world.approach_poses(name)
        if not poses:
            return False, {"approach_poses": 0}
        d = world._grid.distance(tuple(world._true_base()[:2]), tuple(poses[0][:2]))
        return True, {"path_m": round(d, 2)}
    if pred == "detected":
        return name in world._detected, {"scan": name in world._detected}
    if pred == "graspable":
        if so.articulation is not None:
            return True, {"handle": True}
        # what grasp sampling will report once the object is in view (the domain's
        # convention): a pill box in a shut drawer is graspable; scanning it first needs the
        # drawer open, and the grasp skill refuses what it has not seen
        if not so.free:
            return False, {}
        if so.type == "heavy":
            return len(world._spec.arms) > 1, {"arms": 2}
        return fits_hand(world, name), {}
    if pred == "reachable":
        if not near(world, name):
            return predicted_reachable(world, name)
        if world._held is not None and world._held.obj == name:
            return True, {"held": True}
        return reachable(world, name)
    if pred == "placeable":
        if not so.takes_objects:
            return False, {}
        probe = world._held.obj if world._held is not None else None
        if probe is None:
            probe = next(
                o.name for o in world._built.scene.objects if o.type == "portable" or o.free
            )
        spot = find_spot(world, name, probe)
        return spot is not None, {} if spot is None else {
            "spot": [round(float(v), 2) for v in spot[0]]
        }
    if pred == "holding":
        return bool(world._held and world._held.obj == name), {}
    if pred == "opened":
        return is_open(world, name), {}
    return False, {"unknown predicate": pred}
