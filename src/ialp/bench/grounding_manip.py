"""``ialp bench grounding --predicates graspable,reachable,placeable``: manipulation
perception against what the simulator does.

For each scene and seed the simulated room is reset with ``perception=map`` (seed 0 as
written, later seeds with the portable objects moved), then, ``poses`` times, a target is drawn
among the task's items, openables and surfaces and the robot is put near the base pose its own
``move`` would drive to — displaced by a few centimetres (σ 5 cm, 0.1 rad), or, one time in
three, 25–50 cm further back so that some targets fall out of reach. It observes, scans the
target, and every ``graspable``/``reachable``/``placeable`` fact over the task's objects is
computed (timed together, after ``find``'s plans, which they reuse, as in a step) and judged:

* ``graspable X`` (the target, an item or openable): executing it in the simulator lifts the
  item (opens the drawer or door). A true answer is judged by the grasp perception chose (from
  where the robot stands, else after ``adjust``, else from the move pose); a false one by the
  stand-in's grasps from the same poses — if any lifts it, the answer was wrong. Objects that
  are neither items nor openables are never graspable (the grasp skill refuses them);
* ``reachable X`` (items, openables, surfaces but the floor): IK on the simulator's true
  geometry succeeds, and the arm at the solution does not collide with the scene, from the
  same base pose the fact was computed from: a true answer is judged at the hand pose(s)
  perception chose, a false one at the stand-in's grasp, handle or place poses of X. Where the robot
  is at X this is the ``reachable`` row; elsewhere the fact is a prediction from the pose
  ``move`` would drive to, judged in its own row, leaving out objects not seen closely yet
  (their count is reported);
* ``placeable X`` (surfaces and shelves): an object put at the release point comes to rest on
  X after the physics settles (for a false answer: at the stand-in's free spot, if it has one).

Each judgement restores the simulator's state afterwards.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ialp.bench.grounding_counts import Counts, GroundingReport

__all__ = ["MANIPULATION", "run_manipulation"]

MANIPULATION = ("graspable", "reachable", "placeable")
FAR = "reachable from the move pose"


class _Snapshot:
    def __init__(self, w: Any) -> None:
        d = w._built.data
        self.qpos, self.qvel = d.qpos.copy(), d.qvel.copy()
        self.base = w._robot.base.copy()
        self.joints = dict(w._robot.joints)
        self.closure = dict(w._closure)
        self.targets = dict(w._joint_targets)
        self.held = w._held
        self.detected = set(w._detected)
        self.error = w._base_error.copy()
        c = w.mapper.clouds if w.mapper is not None else None
        self.clouds = (
            None
            if c is None
            else (
                c.keys.copy(),
                c.points.copy(),
                c.owner.copy(),
                list(c.names),
                dict(c._index),
                c.version,
                dict(c.touched),
            )
        )

    def restore(self, w: Any) -> None:
        d = w._built.data
        d.qpos[:], d.qvel[:] = self.qpos, self.qvel
        w._robot.base = self.base.copy()
        w._robot.joints.clear()
        w._robot.joints.update(self.joints)
        w._closure = dict(self.closure)
        w._joint_targets = dict(self.targets)
        w._held = self.held
        w._detected = set(self.detected)
        w._base_error = self.error.copy()
        w._apply_robot()
        w._rasterise(w._grid)
        if self.clouds is not None:  # perception forgets what the judging made it see
            c = w.mapper.clouds
            c.keys, c.points, c.owner, c.names, c._index, c.version, c.touched = (
                self.clouds[0].copy(),
                self.clouds[1].copy(),
                self.clouds[2].copy(),
                list(self.clouds[3]),
                dict(self.clouds[4]),
                self.clouds[5],
                dict(self.clouds[6]),
            )
            c._cache.clear()
        if w.manip is not None:
            m = w.manip
            m.released()
            m._grasps.clear()
            m._reach.clear()
            m._surf.clear()
            m.chosen_grasp.clear()
            w.mapper.skip = ()


def _teleport(w: Any, pose: Sequence[float]) -> None:
    w._robot.base = np.array(pose, float)
    w._base_error = np.zeros(3)
    w._apply_robot()
    w._detected.clear()
    w.mapper.forget_view()


def _look(w: Any, target: str) -> None:
    from ialp.pddl.model import GroundAction

    w.observe()
    if w.robot_near(target):
        w.execute(GroundAction("scan", (target,)))


def _succeeds(w: Any, target: str, kind: str, goal: Sequence[float] | None, perceive: bool) -> bool:
    """Whether the simulator's skill lifts (or opens) ``target``: from here, after ``adjust``
    (with perception), from the move pose and after ``adjust`` there; with ``perceive`` off,
    the stand-in's grasps from here and the move pose."""
    from ialp.pddl.model import GroundAction
    from ialp.sim import perception

    if kind == "openable":
        so = w._built.scene.object(target)
        name = "pull" if so.articulation and so.articulation.joint == "slide" else "rotate"
    else:
        name = "grasp"
    saved = w.manip
    if not perceive:
        w.manip = None
    try:
        # the robot's ways to a grasp: from here, after adjusting here, from the pose move
        # drives to, and after adjusting there (move, adjust, grasp is how plans go)
        tries = ["here", "adjust", "goal", "goal+adjust"] if perceive else ["here", "goal"]
        for how in tries:
            snap = _Snapshot(w)
            if how == "adjust":
                r = w.execute(GroundAction("adjust", (target,)))
                if not r.ok:
                    continue
                w.observe()
                w.execute(GroundAction("scan", (target,)))
            elif how in ("goal", "goal+adjust"):
                if goal is None:
                    continue
                w.manip = saved
                _teleport(w, goal)
                _look(w, target)
                if how == "goal+adjust":
                    r = w.execute(GroundAction("adjust", (target,)))
                    if not r.ok:
                        snap.restore(w)
                        continue
                    w.observe()
                    w.execute(GroundAction("scan", (target,)))
                if not perceive:
                    w.manip = None
            r = w.execute(GroundAction(name, (target,)))
            ok = r.ok and (
                (w._held is not None and w._held.obj == target)
                if name == "grasp"
                else perception.is_open(w, target)
            )
            snap.restore(w)
            if ok:
                return True
        return False
    finally:
        w.manip = saved


def _arm_free(w: Any, arm: str, q: np.ndarray, allowed: set[str]) -> bool:
    from ialp.sim import skills

    saved = skills._arm_q(w, arm)
    skills._set_arm(w, arm, q)
    w._apply_robot()
    hits = skills._collisions(w, allowed)
    skills._set_arm(w, arm, saved)
    w._apply_robot()
    return not hits


def _reach_truth(w: Any, name: str, base: Sequence[float]) -> bool:
    """IK without collision on the true geometry from ``base`` (privileged)."""
    from ialp.sim import perception

    saved = (w._robot.base.copy(), w._base_error.copy())
    w._robot.base = np.array(base, float)
    w._base_error = np.zeros(3)
    w._apply_robot()
    try:
        with w.privileged_only():
            so = w._built.scene.object(name)
            support = so.on or so.inside
            allowed = {name} | ({support} if support else set())
            if so.type == "heavy":
                sols = w.two_hand_solutions(name)
                return sols is not None and all(
                    _arm_free(w, arm, at, allowed) for arm, (_p, at, _x, _a) in sols.items()
                )
            if so.free:
                for arm in w._spec.arms:
                    for p, a in perception.grasp_candidates(w, name, arm):
                        at = w.ik(arm, p, a)
                        if (
                            at.ok
                            and w.ik(arm, p - 0.12 * a, a).ok
                            and _arm_free(w, arm, at.q, allowed)
                        ):
                            return True
                return False
            if so.shape in ("drawer", "door"):
                h = w.handle_point(name)
                a = -w.front_axis(name) if so.shape == "drawer" else -w.object_T(name)[:3, 0]
                back = 0.15 if so.shape == "drawer" else 0.08  # the pull/rotate skills' approach
                return any(
                    (r := w.ik(arm, h - 0.03 * a, a)).ok
                    and w.ik(arm, h - back * a, a).ok
                    and _arm_free(w, arm, r.q, allowed)
                    for arm in w._spec.arms
                )
            p = w.target_point(name)
            if w._kind(name) == "surface":  # the place pose; anything else: the reach skill's
                p = p + np.array([0, 0, 0.12])
            a = p - np.array([base[0], base[1], p[2]])
            a = a / (np.linalg.norm(a) or 1)
            return any(
                (r := w.ik(arm, p, a)).ok and _arm_free(w, arm, r.q, allowed)
                for arm in w._spec.arms
            )
    finally:
        w._robot.base, w._base_error = saved
        w._apply_robot()


def _choice_truth(w: Any, name: str, ch: Any, base: Sequence[float]) -> bool:
    """IK without collision on the true geometry, from ``base``, for every hand of the choice
    perception made (and the approach pose before it)."""
    saved = (w._robot.base.copy(), w._base_error.copy())
    w._robot.base = np.array(base, float)
    w._base_error = np.zeros(3)
    w._apply_robot()
    try:
        with w.privileged_only():
            so = w._built.scene.object(name)
            support = so.on or so.inside
            allowed = {name} | ({support} if support else set())
            for arm, p, a in zip(ch.arms, ch.positions, ch.approaches, strict=True):
                p, a = np.asarray(p), np.asarray(a)
                r = w.ik(arm, p, a)
                if not r.ok or not _arm_free(w, arm, r.q, allowed):
                    return False
                if ch.pre > 0 and not w.ik(arm, p - ch.pre * a, a).ok:
                    return False
            return True
    finally:
        w._robot.base, w._base_error = saved
        w._apply_robot()


def _rests_at(w: Any, probe: str, surface: str, spot: Sequence[float]) -> bool:
    """Put ``probe`` with its bottom at ``spot`` and let the physics settle (privileged)."""
    snap = _Snapshot(w)
    try:
        lo, hi = w.object_aabb(probe)
        adr = w._built.free_qpos[probe]
        q = w._built.data.qpos
        q[adr : adr + 2] += np.asarray(spot[:2]) - (lo[:2] + hi[:2]) / 2
        q[adr + 2] += spot[2] + 0.005 - lo[2]
        w._built.data.qvel[:] = 0
        w._apply_robot()
        w._settle(0.6)
        return bool(w._rests(probe, surface, "on"))
    finally:
        snap.restore(w)


def run_manipulation(
    *,
    scenes: Sequence[str] = ("room", "studio"),
    seeds: int = 3,
    poses: int = 6,
    predicates: Sequence[str] = MANIPULATION,
    miss_rate: float = 0.0,
    confusion_rate: float = 0.0,
    lookup: str = "minilm",
    task: str = "take_pillbox",
    first_seed: int = 0,
    pictures: Path | None = None,
    progress: Any = None,
) -> GroundingReport:
    from ialp.sim import perception as sim_perception
    from ialp.sim.world import SimConfig, SimWorld
    from ialp.tasks import get_task

    cond = f"miss {miss_rate:g}, confusion {confusion_rate:g}"
    report = GroundingReport(cond, {p: Counts() for p in predicates})
    if "reachable" in predicates:  # where the robot is not at X: a prediction, judged apart
        report.counts[FAR] = Counts()
    report.extra = {
        "chosen_grasp_lifted": 0,
        "chosen_grasp_tried": 0,
        "unobserved_prior": 0,
        "far_unobserved_left_out": 0,
    }
    tk = get_task(task)
    names = [o.name for o in tk.objects]
    for scene in scenes:
        for seed in range(first_seed, first_seed + seeds):
            world = SimWorld(
                SimConfig(
                    scene=scene,
                    perception="map",
                    miss_rate=miss_rate,
                    confusion_rate=confusion_rate,
                    lookup=lookup,
                    shuffle=seed > 0,
                )
            )
            try:
                world.reset(tk, seed=seed)
                rng = np.random.default_rng(2000 + seed)
                kinds = {n: world._kind(n) for n in names}
                targets = [
                    n
                    for n in names
                    if kinds[n] in ("item", "heavy", "openable", "surface") and n != "floor"
                ]
                start = _Snapshot(world)
                for k in range(poses):
                    start.restore(world)
                    target = targets[int(rng.integers(len(targets)))]
                    goal = world._move_goal(target)
                    if goal is None:
                        if progress is not None:
                            progress()
                        continue
                    x, y, yaw = goal
                    if rng.random() < 1 / 3:
                        back = float(rng.uniform(0.25, 0.5))
                        pose = (x - back * math.cos(yaw), y - back * math.sin(yaw), yaw)
                    else:
                        dx, dy = rng.normal(0.0, 0.05, 2)
                        pose = (x + dx, y + dy, yaw + float(rng.normal(0.0, 0.1)))
                    if not world.collision_grid().is_free(pose[:2]):
                        pose = goal
                    _teleport(world, pose)
                    _look(world, target)
                    # as in a step: find's plans (the move poses far-away reachable reuses)
                    # are made when the observation is perceived, before these predicates
                    for n in names:
                        sim_perception._from_map(world, "find", n)
                    t0 = time.perf_counter()
                    facts = {
                        (p, n): sim_perception._from_manipulation(world, p, n)
                        for p in predicates
                        for n in names
                    }
                    report.step_seconds.append(time.perf_counter() - t0)
                    chosen = dict(world.manip.chosen_grasp)  # before judging changes it
                    if pictures is not None and seed == first_seed and k < 3:
                        from ialp.grounding.pictures import write_manipulation_pictures

                        write_manipulation_pictures(
                            world, target, pictures / f"{scene}-{k}-{target}"
                        )
                    for (p, n), (value, evidence, _c) in facts.items():
                        row = p
                        if p == "reachable" and evidence.get("from", "here") != "here":
                            row = FAR
                            if evidence.get("observed") is False:  # it has not been seen
                                report.extra["far_unobserved_left_out"] += 1
                                continue
                        truth = _judge(
                            world, p, n, kinds[n], target, goal, bool(value), report, chosen
                        )
                        if truth is None:
                            continue
                        if evidence.get("observed") is False:
                            report.extra["unobserved_prior"] += 1
                        report.counts[row].add(bool(value), truth)
                        if bool(value) != truth:
                            report.errors.append(
                                {
                                    "scene": scene,
                                    "seed": seed,
                                    "pose": k,
                                    "target": target,
                                    "atom": f"({p} {n})",
                                    "row": row,
                                    "predicted": bool(value),
                                    "truth": truth,
                                    "evidence": evidence,
                                }
                            )
                    if progress is not None:
                        progress()
            finally:
                world.close()
    return report


def _judge(
    w: Any,
    pred: str,
    name: str,
    kind: str,
    target: str,
    goal: Sequence[float],
    predicted: bool,
    report: GroundingReport,
    chosen: dict[str, Any],
) -> bool | None:
    """The truth of one atom (``None``: not judged at this pose)."""
    from ialp.sim import perception

    if name == "floor":
        return None
    if pred == "graspable":
        if kind in ("surface", "other"):
            return False
        if name != target:
            return None
        if predicted:
            ok = _succeeds(w, name, kind, goal, perceive=True)
            report.extra["chosen_grasp_tried"] += 1
            report.extra["chosen_grasp_lifted"] += int(ok)
            return ok or _succeeds(w, name, kind, goal, perceive=False)
        return _succeeds(w, name, kind, goal, perceive=False)
    if pred == "reachable":
        if kind == "other":  # a person, a coat stand: only `reach` touches them (no effect)
            return None
        if w._held is not None and w._held.obj == name:
            return True
        near = w.robot_near(name)
        base = w._robot.base if near else w._move_goal(name)
        if base is None:
            return False
        ch = chosen.get(name) if predicted else None
        if ch is not None:  # is the hand pose perception chose truly reachable?
            return _choice_truth(w, name, ch, base)
        return _reach_truth(w, name, base)
    if pred == "placeable":
        if kind != "surface":
            return None
        portable = [
            o.name
            for o in w._require().objects
            if o.type == "portable" and o.name in w._built.free_qpos
        ]
        # the smallest portable object: perception sizes an empty hand's probe like it
        probe = min(
            portable, key=lambda n: float(np.prod(w._built.scene.object(n).size[:2])), default=None
        )
        if probe is None:
            return None
        res = w.manip.release.get(name)
        if predicted and res is not None and res.ok:
            return _rests_at(w, probe, name, res.release)
        with w.privileged_only():
            spot = perception.find_spot(w, name, probe)
        return spot is not None and _rests_at(w, probe, name, spot[0])
    return None
