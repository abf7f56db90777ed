"""Grounding predicates for manipulation: ``graspable``, ``reachable`` and ``placeable``.

:class:`ManipulationPerception` answers them from what the robot itself has: the fine cloud of
its frames (:class:`~ialp.grounding.clouds.CloudStore`), the instances its map matched to a
name (:class:`~ialp.grounding.mapping.MapPerception`), the base pose it believes it has, the
robot model (hand geometry, a reachability map per arm, inverse kinematics) and the task's
types of its objects (an item, a heavy item, an openable, a surface or shelf):

* ``graspable X``: an item — grasps sampled on X's cloud survive (:mod:`ialp.grounding.grasps`;
  both hands across a heavy item); an openable — a handle protrudes from its front face.
  An item whose cloud the robot has not seen closely enough keeps the domain's convention (it
  is taken to be graspable until its cloud says otherwise), with confidence 0.5 and
  ``observed: false`` in its evidence;
* ``reachable X``: some surviving grasp (the handle, or the place pose above the release point
  for surfaces) lands in a reachability-map cell with at least ``threshold`` samples from the
  base pose — where the robot stands when it is at X, else the goal pose a ``move`` would
  drive to — and inverse kinematics confirms the best of them;
* ``placeable X``: a free top surface fits the held object's footprint (or a nominal probe when
  nothing is held) (:mod:`ialp.grounding.surfaces`); the release point is the evidence.

The choices are kept (:attr:`chosen_grasp`, :attr:`release`) so that the skills execute what
the predicates found. :meth:`propose_base` inverts the reachability map for ``adjust``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ialp.grounding.clouds import CloudStore
from ialp.grounding.grasps import Grasp, GraspResult, HandGeometry, sample_grasps
from ialp.grounding.mapping import MapPerception, Verdict
from ialp.grounding.reachability import BasePose, ReachabilityMap, base_poses
from ialp.grounding.surfaces import SurfaceResult, free_surface

__all__ = ["Choice", "ManipulationPerception"]

#: Footprint radius and height (m) assumed for ``placeable`` when the hand holds nothing.
PROBE = (0.05, 0.15)
PRE_GRASP = 0.12  # the grasp skill's approach distance (m)


@dataclass(frozen=True)
class Choice:
    """What ``reachable`` chose for an object: the arm(s) and the hand pose(s), world frame."""

    arms: tuple[str, ...]
    positions: tuple[tuple[float, ...], ...]
    approaches: tuple[tuple[float, ...], ...]
    grasp: Grasp | None = None
    pre: float = 0.0  # the approach distance the skill also needs in reach (m), 0: none


IK = Callable[[str, np.ndarray, np.ndarray, np.ndarray], Any]  # (arm, p, a, base) -> .ok


def _base_T(pose: Sequence[float]) -> np.ndarray:
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    T = np.eye(4)
    T[:3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    T[:3, 3] = [x, y, 0.0]
    return T


class ManipulationPerception:
    """See the module docstring. ``kind(name)`` gives ``item``, ``heavy``, ``openable``,
    ``surface`` or ``other`` from the task's types; ``ik(arm, p, a, base)`` solves the arm's
    inverse kinematics for a world point and approach from a base pose."""

    def __init__(
        self,
        mapper: MapPerception,
        clouds: CloudStore,
        *,
        hands: Mapping[str, HandGeometry],
        maps: Mapping[str, ReachabilityMap],
        ik: IK,
        kind: Callable[[str], str],
        threshold: int = 1,
        spread: int = 1,
        confirm: int = 5,
        min_points: int = 25,
        free: Callable[[np.ndarray], np.ndarray] | None = None,
        goal: Callable[[str], Sequence[float] | None] | None = None,
        arm_points: Callable[[str, np.ndarray, np.ndarray], np.ndarray] | None = None,
        link_radius: float = 0.05,
    ) -> None:
        self.mapper = mapper
        self.clouds = clouds
        self.hands = dict(hands)
        self.maps = dict(maps)
        self.arms = tuple(self.maps)
        self.ik = ik
        self.kind = kind
        self.threshold = threshold
        self.spread = spread
        self.confirm = confirm
        self.min_points = min_points
        self.free = free
        self.goal = goal
        self.arm_points = arm_points
        self.link_radius = link_radius
        self.held: str | None = None
        self.held_size: tuple[float, float] | None = None  # footprint radius, height
        self.chosen_grasp: dict[str, Choice] = {}
        self.release: dict[str, SurfaceResult] = {}
        self._grasps: dict[tuple[Any, ...], GraspResult] = {}
        self._reach: dict[tuple[Any, ...], Verdict] = {}
        self._surf: dict[tuple[Any, ...], SurfaceResult] = {}
        self.seconds = 0.0

    # --- clouds ------------------------------------------------------------------------------
    def _key(self, name: str) -> str | None:
        m = self.mapper.match(name)
        return None if m is None else m.instance.key

    def cloud(self, name: str, *, scene: bool = True) -> tuple[np.ndarray, np.ndarray, str | None]:
        """The object's points and (with ``scene``) the scene's points around it (the object's
        left out)."""
        key = self._key(name)
        if key is None:
            return np.zeros((0, 3)), np.zeros((0, 3)), None
        obj = self.clouds.instance(key)
        if not len(obj) or not scene:
            return obj, np.zeros((0, 3)), key
        lo, hi = obj.min(0) - 0.3, obj.max(0) + 0.3
        pts, owner = self.clouds.around(lo, hi)
        idx = self.clouds.names.index(key)
        return obj, pts[owner != idx], key

    def _version(self, key: str | None) -> int:
        return -1 if key is None else self.clouds.touched.get(key, -1)

    # --- graspable ---------------------------------------------------------------------------
    def grasps(self, name: str, pose: Sequence[float]) -> GraspResult:
        key = self._key(name)
        k = self.kind(name)
        ck = (name, key, self._version(key), round(pose[0], 1), round(pose[1], 1))
        if ck in self._grasps:
            return self._grasps[ck]
        obj, scene, key = self.cloud(name)
        hand = self.hands[self.arms[0]] if k != "heavy" else _bimanual()
        res = sample_grasps(
            obj, scene, hand, robot_xy=(float(pose[0]), float(pose[1])), min_points=self.min_points
        )
        if k == "heavy":  # both hands from the sides: keep the grasps closing across the base
            res = GraspResult(
                tuple(g for g in res.grasps if g.kind == "side" and abs(g.closing[2]) < 0.3),
                res.points,
                res.pairs,
                res.rejected,
                res.reason,
            )
        self._grasps = {c: v for c, v in self._grasps.items() if c[0] != name}
        self._grasps[ck] = res
        return res

    def graspable(self, name: str, pose: Sequence[float]) -> Verdict:
        t = time.perf_counter()
        try:
            return self._graspable(name, pose)
        finally:
            self.seconds += time.perf_counter() - t

    def _graspable(self, name: str, pose: Sequence[float]) -> Verdict:
        k = self.kind(name)
        if self.held == name:
            return Verdict(True, {"held": True})
        if k == "openable":
            h = self.handle(name, pose)
            if h is None:
                obj, _s, _k = self.cloud(name, scene=False)
                seen = int(((obj[:, 2] > 0.2) & (obj[:, 2] < 1.4)).sum()) if len(obj) else 0
                if seen < self.min_points:  # its front at hand height not seen yet
                    return Verdict(
                        True,
                        {
                            "observed": False,
                            "points": seen,
                            "reason": "its front not seen closely yet: the domain's convention",
                        },
                        0.5,
                    )
                return Verdict(False, {"reason": "no handle protrudes from its front"}, 0.8)
            return Verdict(True, {"handle": [round(v, 3) for v in h[0]]}, 0.9)
        if k not in ("item", "heavy"):
            return Verdict(False, {"reason": f"a {k}, not an item or a handle"})
        if k == "heavy" and len(self.arms) < 2:
            return Verdict(False, {"reason": "a heavy item needs two arms"})
        res = self.grasps(name, pose)
        if res.points < self.min_points:
            return Verdict(
                True,
                {
                    "observed": False,
                    "points": res.points,
                    "reason": "not seen closely yet: the domain's convention holds until then",
                },
                0.5,
            )
        ev: dict[str, Any] = {"grasps": len(res.grasps), "points": res.points, "pairs": res.pairs}
        if not res.grasps:
            return Verdict(False, {**ev, "reason": res.reason}, 0.8)
        ev["best"] = res.grasps[0].summary()
        return Verdict(True, ev, min(1.0, 0.5 + res.grasps[0].score / 2))

    def _front_at_hand_height(
        self, name: str, pose: Sequence[float]
    ) -> tuple[np.ndarray, np.ndarray] | None:
        """The point of an openable's cloud nearest ``pose`` between 0.8 and 1.1 m (where a
        handle would be; 1 m up on its nearest side when none is that high) and the horizontal
        approach towards it: a far door's handle is a few centimetres the cloud cannot
        resolve, but its front is seen."""
        obj, _scene, _key = self.cloud(name, scene=False)
        if len(obj) < 20:
            return None
        band = obj[(obj[:, 2] >= 0.8) & (obj[:, 2] <= 1.1)]
        pts = band if len(band) else obj
        d = np.hypot(pts[:, 0] - pose[0], pts[:, 1] - pose[1])
        p = pts[int(np.argmin(d))].copy()
        if not len(band):
            p[2] = min(1.0, float(obj[:, 2].max()))
        a = np.array([p[0] - pose[0], p[1] - pose[1], 0.0])
        n = float(np.linalg.norm(a))
        if n < 1e-6:
            return None
        return p, a / n

    def handle(self, name: str, pose: Sequence[float]) -> tuple[np.ndarray, np.ndarray] | None:
        """A handle on an openable's front: the points that protrude 1–8 cm from the face
        nearest the robot; (its centre, the approach towards it) in the world."""
        obj, _scene, _key = self.cloud(name, scene=False)
        obj = obj[(obj[:, 2] > 0.2) & (obj[:, 2] < 1.4)] if len(obj) else obj  # hand height
        if len(obj) < 20:
            return None
        c = obj.mean(0)
        d = np.array([pose[0] - c[0], pose[1] - c[1], 0.0])
        if np.linalg.norm(d) < 1e-6:
            return None
        d /= np.linalg.norm(d)
        lateral = np.array([-d[1], d[0], 0.0])
        s, t = obj @ d, obj @ lateral
        # the front face as a line s = c0 + c1 t seen from above (the view may be oblique),
        # fitted to the front part of the points, then to its inliers
        X = np.stack([np.ones(len(t)), t], 1)
        sel = s >= np.percentile(s, 60)
        for _ in range(3):
            if sel.sum() < 5:
                return None
            coef, *_ = np.linalg.lstsq(X[sel], s[sel], rcond=None)
            r = s - X @ coef
            sel = np.abs(r) <= 0.012
        out = (r > 0.015) & (r < 0.1)
        if out.sum() < 4:
            return None
        h = np.median(obj[out], axis=0)
        normal = np.array([d[0] - coef[1] * lateral[0], d[1] - coef[1] * lateral[1], 0.0])
        normal /= np.linalg.norm(normal)
        return h, -normal

    # --- placeable ---------------------------------------------------------------------------
    def surface(self, name: str, prefer: np.ndarray | None) -> SurfaceResult:
        key = self._key(name)
        size = self.held_size or PROBE
        ck = (
            name,
            key,
            self._version(key),
            size,
            None if prefer is None else tuple(np.round(prefer, 1)),
        )
        if ck not in self._surf:
            obj, scene, key = self.cloud(name)
            self._surf = {c: v for c, v in self._surf.items() if c[0] != name}
            self._surf[ck] = free_surface(obj, scene, size[0], size[1], prefer=prefer)
        return self._surf[ck]

    def placeable(self, name: str, pose: Sequence[float]) -> Verdict:
        t = time.perf_counter()
        try:
            if self.kind(name) != "surface":
                return Verdict(False, {"reason": f"a {self.kind(name)}, not a surface"})
            prefer = (_base_T(pose) @ np.array([0.55, -0.15, 0.85, 1.0]))[:3]
            res = self.surface(name, prefer)
            self.release[name] = res
            if not res.ok:
                seen = len(self.cloud(name, scene=False)[0])
                if seen < 4 * self.min_points:  # not seen closely yet: the domain's convention
                    return Verdict(
                        True,
                        {"observed": False, "points": seen, "reason": res.reason},
                        0.5,
                    )
                return Verdict(False, {"reason": res.reason}, 0.8)
            s = res.chosen
            ev = {
                "release": [round(v, 3) for v in res.release],  # type: ignore[union-attr]
                "height_m": s.height if s else None,
                "free_area_m2": s.free_area if s else None,
                "clearance_m": (
                    round(s.clearance, 2) if s and math.isfinite(s.clearance) else None
                ),
                "footprint_m": (self.held_size or PROBE)[0],
            }
            return Verdict(True, ev, 0.9)
        finally:
            self.seconds += time.perf_counter() - t

    # --- reachable ---------------------------------------------------------------------------
    def targets(self, name: str, pose: Sequence[float], *, predict: bool = False) -> list[Choice]:
        """Hand poses (world) that would work on ``name`` from ``pose``, best first. With
        ``predict`` (``pose`` is where the robot would stand, not where it is), an openable
        whose handle the cloud does not resolve yet is worked at its front at hand height."""
        k = self.kind(name)
        if k == "item":
            return [
                Choice((arm,), (g.position,), (g.approach,), g, PRE_GRASP)
                for g in self.grasps(name, pose).grasps
                for arm in self.arms
            ]
        if k == "heavy":
            out = []
            obj, _s, _k = self.cloud(name, scene=False)
            top = float(obj[:, 2].max()) if len(obj) else 0.0
            for g in self.grasps(name, pose).grasps:
                if len(self.arms) < 2:
                    break
                p, a, c = np.array(g.position), np.array(g.approach), np.array(g.closing)
                c = np.array([c[0], c[1], 0.0]) / (np.linalg.norm(c[:2]) or 1.0)
                left = np.array([-a[1], a[0], 0.0])  # the base's left, facing the object
                side = c if c @ left > 0 else -c
                p[2] = max(p[2], top - 0.045)  # grip near the rim, 1 cm into the wall
                pr = p - side * (g.width / 2 - 0.01)
                pl = p + side * (g.width / 2 - 0.01)
                for tilt in (0.0, 1.0):  # straight in from the sides, then from above the rim
                    ar = side + tilt * np.array([0.0, 0.0, -1.0])
                    al = -side + tilt * np.array([0.0, 0.0, -1.0])
                    ar, al = ar / np.linalg.norm(ar), al / np.linalg.norm(al)
                    out.append(
                        Choice(
                            ("right", "left"),
                            (tuple(pr), tuple(pl)),
                            (tuple(ar), tuple(al)),
                            g,
                            0.1,
                        )
                    )
            return out
        if k == "openable":
            h = self.handle(name, pose)
            if h is None and predict:
                h = self._front_at_hand_height(name, pose)
            if h is None:
                return []
            p = h[0] - 0.03 * h[1]  # the pull skill's grip, 3 cm before the handle
            return [Choice((arm,), (tuple(p),), (tuple(h[1]),), pre=0.12) for arm in self.arms]
        if k == "surface":
            prefer = (_base_T(pose) @ np.array([0.55, -0.15, 0.85, 1.0]))[:3]
            res = self.surface(name, prefer)
            if not res.ok:
                return []
            p = np.array(res.release) + np.array([0.0, 0.0, 0.12])
            a = np.array([p[0] - pose[0], p[1] - pose[1], 0.0])
            a /= np.linalg.norm(a) or 1.0
            return [Choice((arm,), (tuple(p),), (tuple(a),)) for arm in self.arms]
        obj, _s, _k = self.cloud(name, scene=False)
        if not len(obj):
            return []
        # the reach skill's point: the object's nearest side, at most 1 m high
        d = np.hypot(obj[:, 0] - pose[0], obj[:, 1] - pose[1])
        p = obj[int(np.argmin(d))].copy()
        p[2] = min(float(obj[:, 2].max()), 1.0)
        a = np.array([p[0] - pose[0], p[1] - pose[1], 0.0])
        a /= np.linalg.norm(a) or 1.0
        return [Choice((arm,), (tuple(p),), (tuple(a),)) for arm in self.arms]

    def map_scores(self, choices: Sequence[Choice], pose: Sequence[float]) -> np.ndarray:
        """Per choice, the smallest visit count over its hands in the arms' maps, from the
        base pose ``pose``; manipulability (< 1) breaks ties."""
        if not choices:
            return np.zeros(0)
        Ti = np.linalg.inv(_base_T(pose))
        rows: list[tuple[int, str, np.ndarray, np.ndarray]] = []
        for i, ch in enumerate(choices):
            for arm, p, a in zip(ch.arms, ch.positions, ch.approaches, strict=True):
                p, a = np.asarray(p), np.asarray(a)
                rows.append((i, arm, (Ti @ np.array([*p, 1.0]))[:3], Ti[:3, :3] @ a))
        score = np.full(len(choices), np.inf)
        manip = np.zeros(len(choices))
        for arm in {r[1] for r in rows}:
            sel = [r for r in rows if r[1] == arm]
            n, m = self.maps[arm].lookup(
                np.array([r[2] for r in sel]), np.array([r[3] for r in sel]), spread=self.spread
            )
            for (i, *_), c, mm in zip(sel, n, m, strict=True):
                score[i] = min(score[i], float(c))
                manip[i] = max(manip[i], float(mm))
        score[~np.isfinite(score)] = 0
        return score + np.minimum(manip, 0.999)

    def reachable(self, name: str, pose: Sequence[float], *, near: bool) -> Verdict:
        """From ``pose`` when ``near``, else from the pose ``move`` would drive to."""
        t = time.perf_counter()
        try:
            return self._reachable(name, pose, near)
        finally:
            self.seconds += time.perf_counter() - t

    def _reachable(self, name: str, pose: Sequence[float], near: bool) -> Verdict:
        if self.held == name:
            return Verdict(True, {"held": True})
        frm = "here"
        if not near:
            if self.goal is not None:
                goal = self.goal(name)
            else:
                plan = self.mapper.plan(name, pose)
                goal = None if plan is None else (plan.goal.x, plan.goal.y, plan.goal.yaw)
            if goal is None:
                return Verdict(False, {"reason": "no base pose to reach it from is known"}, 0.7)
            pose = tuple(float(v) for v in goal)
            frm = "the pose move drives to"
        key = self._key(name)
        ck = (name, key, self._version(key), self.held, tuple(round(v, 2) for v in pose))
        if ck in self._reach:
            v = self._reach[ck]
            return v
        choices = self.targets(name, pose, predict=not near)
        if not choices:
            why = "nothing to reach: no grasp, handle or free place"
            ev0: dict[str, Any] = {"from": frm}
            seen = len(self.cloud(name, scene=False)[0])
            if seen < 4 * self.min_points or (
                self.kind(name) in ("item", "heavy")
                and self.grasps(name, pose).points < self.min_points
            ):
                why = "not seen closely yet: nothing to reach for"
                ev0["observed"] = False
            v = Verdict(False, {"reason": why, **ev0}, 0.7)
            self._reach[ck] = v
            return v
        score = self.map_scores(choices, pose)
        order = [i for i in np.argsort(-score, kind="stable") if score[i] >= self.threshold]
        ev: dict[str, Any] = {"from": frm, "candidates": len(choices), "in_map": len(order)}
        if not order:
            v = Verdict(False, {**ev, "reason": "no hand pose lands in a reachable cell"}, 0.8)
            self._reach[ck] = v
            return v
        base = np.asarray(pose, float)
        hits = 0
        for i in order[: self.confirm]:
            ch = choices[i]
            ok = True
            for arm, p, a in zip(ch.arms, ch.positions, ch.approaches, strict=True):
                p, a = np.asarray(p), np.asarray(a)
                pre = ch.pre
                r = self.ik(arm, p, a, base)
                if not r.ok or (pre > 0 and not self.ik(arm, p - pre * a, a, base).ok):
                    ok = False
                    break
                if self._arm_hits(name, arm, r.q, base):
                    ok = False
                    hits += 1
                    break
            if ok:
                self.chosen_grasp[name] = ch
                ev.update(
                    arms=list(ch.arms),
                    map_count=int(score[i]),
                    ik=True,
                    manipulability=round(float(score[i] % 1), 3),
                )
                if ch.grasp is not None:
                    ev["grasp"] = ch.grasp.summary()
                v = Verdict(True, ev, 0.95)
                self._reach[ck] = v
                return v
        why = "IK found no solution for the best map cells"
        if hits:
            why = f"the arm would hit the scene's points at {hits} IK solution(s)"
        v = Verdict(False, {**ev, "reason": why}, 0.8)
        self._reach[ck] = v
        return v

    def _arm_hits(self, name: str, arm: str, q: np.ndarray, base: np.ndarray) -> bool:
        """Whether the arm at ``q`` passes within ``link_radius`` of scene points other than
        the target's (for an item, also not its support: points below its bottom)."""
        if self.arm_points is None:
            return False
        from scipy.spatial import cKDTree

        pts = np.asarray(self.arm_points(arm, q, base), float)
        pts = pts[np.linalg.norm(pts - pts[-1], axis=1) > 0.06]  # the hand meets X there
        r = self.link_radius
        scene, owner = self.clouds.around(pts.min(0) - r, pts.max(0) + r)
        key = self._key(name)
        if key is not None and key in self.clouds._index:
            obj = self.clouds.instance(key)
            scene = scene[owner != self.clouds._index[key]]
            if self.kind(name) in ("item", "heavy") and len(obj):
                scene = scene[scene[:, 2] > obj[:, 2].min() + 0.01]
        if not len(scene):
            return False
        d, _ = cKDTree(pts).query(scene, distance_upper_bound=r)
        return bool(np.isfinite(d).sum() >= 3)

    def ordered_choices(
        self, name: str, pose: Sequence[float], *, every: bool = False
    ) -> list[Choice]:
        """The hand poses for ``name`` from ``pose``, the chosen one first, then by map score
        (with ``every``, those the map misses last)."""
        choices = self.targets(name, pose)
        if not choices:
            return []
        score = self.map_scores(choices, pose)
        ranked = np.argsort(-score, kind="stable")
        order = [choices[i] for i in ranked if score[i] >= self.threshold]
        if every:
            order += [choices[i] for i in ranked if score[i] < self.threshold]
        first = self.chosen_grasp.get(name)
        if first is not None:
            order = [first] + [c for c in order if c != first]
        return order

    def propose_base(self, name: str, pose: Sequence[float], *, confirm: int = 8) -> list[BasePose]:
        """Base poses from which ``name`` becomes reachable (the inverted map), nearest the
        robot's pose first, only where the robot's map says the base fits; the first of the
        nearest ``confirm`` that IK confirms for every hand is moved to the front."""
        choices = self.targets(name, pose)
        if not choices:
            return []
        for ch in choices[:3]:
            found = self._base_poses_for(ch, pose)
            for k, b in enumerate(found[:confirm]):
                base = np.array([b.x, b.y, b.yaw])
                if all(
                    self.ik(arm, np.asarray(p), np.asarray(a), base).ok
                    and (
                        ch.pre <= 0
                        or self.ik(
                            arm, np.asarray(p) - ch.pre * np.asarray(a), np.asarray(a), base
                        ).ok
                    )
                    for arm, p, a in zip(ch.arms, ch.positions, ch.approaches, strict=True)
                ):
                    self.chosen_grasp[name] = ch  # what the grasp tries first from there
                    return [b, *found[:k], *found[k + 1 :]]
        return self._base_poses_for(choices[0], pose)

    def _base_poses_for(self, ch: Choice, pose: Sequence[float]) -> list[BasePose]:
        """The inverted map's base poses for every hand of ``ch``."""
        others = [
            (self.maps[arm], np.asarray(q), np.asarray(b))
            for arm, q, b in zip(ch.arms[1:], ch.positions[1:], ch.approaches[1:], strict=True)
        ]
        return base_poses(
            [self.maps[ch.arms[0]]],
            np.asarray(ch.positions[0]),
            np.asarray(ch.approaches[0])[None, :],
            free=self.free,
            near=(pose[0], pose[1]),
            spread=self.spread,
            also=others,
        )

    def picked(self, name: str, size: tuple[float, float] | None) -> None:
        """The hand closed on ``name``: its points leave the cloud and its size is kept."""
        key = self._key(name)
        if key is not None:
            self.clouds.forget(key)
        self.held, self.held_size = name, size
        self.chosen_grasp.pop(name, None)

    def released(self) -> None:
        self.held, self.held_size = None, None


def _bimanual() -> HandGeometry:
    """Both hands as the two fingers of one gripper: across 0.15–0.6 m, from the sides."""
    return HandGeometry(
        max_width=0.6,
        min_width=0.15,
        finger_thickness=0.08,
        finger_reach=0.04,
        finger_back=0.04,
        span=0.05,
        palm_depth=0.0,
        grasp_depth=0.0,
        source="both hands",
        centre_by_width=True,
    )
