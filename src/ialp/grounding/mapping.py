"""Grounding predicates from the robot's own map: ``find``, ``at`` and ``detected``.

:class:`MapPerception` keeps a :class:`~ialp.grounding.voxels.VoxelMap` of every frame the
robot integrated, with the masks its :class:`~ialp.grounding.recognition.Recognizer` found, and
an :class:`~ialp.grounding.occupancy.Occupancy` grid over it. From them, and from where the
robot believes it stands:

* ``find X``: the description of X matches a mapped instance and A* finds a path to a goal pose
  facing it, or the robot is already at it (evidence: the path's length, the goal pose, the
  match score);
* ``at X``: the base's centre is within ``at_distance`` (a number, or a function of the
  object's name) of X's nearest mapped point (the horizontal distance is the evidence);
* ``detected X``: X's mask is in the frame of the robot's last look (its pixels and the match
  score are the evidence).

Where the map has nothing that matches X (the robot has never seen it: it may lie in a shut
drawer), ``find`` and ``at`` are false with ``observed: False`` in their evidence: perception
cannot tell, and the augmentation may keep what the robot's own actions predict instead
(:class:`ialp.augment.predicates.PerceptPredicate`).

Nothing here reads a simulator's state: a real robot feeds it its own frames and poses.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ialp.grounding.lookup import Lookup, Match
from ialp.grounding.occupancy import Occupancy, PlannedPath
from ialp.grounding.recognition import Detection, Recognizer
from ialp.grounding.voxels import VoxelMap
from ialp.observation import CameraFrame

__all__ = ["MapPerception", "Verdict"]


@dataclass(frozen=True)
class Verdict:
    value: bool
    evidence: dict[str, Any] = field(default_factory=dict)
    confidence: float = 1.0


class MapPerception:
    """See the module docstring. ``describe`` turns a domain object name into the text that
    is looked up (default: the name with spaces)."""

    def __init__(
        self,
        recognizer: Recognizer,
        extent: tuple[float, float, float, float],
        *,
        voxel: float = 0.05,
        embed: Callable[[Sequence[str]], np.ndarray] | None = None,
        describe: Callable[[str], str] | None = None,
        at_distance: float | Callable[[str], float] = 1.0,
        min_pixels: int = 30,
        body_radius: float = 0.4,
        occupancy: dict[str, Any] | None = None,
        vocabulary: Sequence[str] = (),
    ) -> None:
        self.body_radius = body_radius
        self.traversed: list[tuple[float, float]] = []
        self.recognizer = recognizer
        self.map = VoxelMap(size=voxel)
        self.grid = Occupancy(extent, **(occupancy or {}))
        self.lookup = Lookup(self.map, embed, vocabulary=vocabulary)
        self.describe = describe or (lambda name: name.replace("_", " "))
        # the names the robot looks for: a mask answers only the name it is closest to
        self.lookup.vocabulary = [self.describe(v).lower() for v in vocabulary]
        self.at_distance = at_distance
        self.min_pixels = min_pixels
        self.view: list[Detection] = []  # the masks of the last look
        self.view_frame: CameraFrame | None = None
        self._dirty = True
        self._plans: dict[tuple[Any, ...], PlannedPath | None] = {}
        self.seconds = 0.0
        self.clouds: Any = None  # a CloudStore kept beside the map (manipulation perception)
        self.skip: tuple[str, ...] = ()  # instances not to store (what the hand holds)

    def integrate(
        self, frame: CameraFrame, pose: Sequence[float] | None = None, *, look: bool = False
    ) -> list[Detection]:
        """Add a frame to the map; ``pose`` (the base's x, y) filters the robot's own body out;
        ``look`` makes it the current view (a scan)."""
        t = time.perf_counter()
        dets = self.recognizer.detect(frame)
        body = None if pose is None else (float(pose[0]), float(pose[1]), self.body_radius)
        if pose is not None:
            self.traversed.append((float(pose[0]), float(pose[1])))
        self.map.integrate(frame, dets, body=body)
        if self.clouds is not None:
            self.clouds.integrate(frame, dets, body=body, skip=self.skip)
        self._dirty = True
        self._plans.clear()
        if look:
            self.view, self.view_frame = dets, frame
        self.seconds += time.perf_counter() - t
        return dets

    def forget_view(self) -> None:
        """The robot moved: what it saw is no longer in view."""
        self.view, self.view_frame = [], None

    def _grid(self) -> Occupancy:
        if self._dirty:
            self.grid.update(self.map, self.traversed)
            self._dirty = False
        return self.grid

    def match(self, name: str) -> Match | None:
        return self.lookup.find(self.describe(name))

    def plan(self, name: str, pose: Sequence[float], **goal_kw: Any) -> PlannedPath | None:
        m = self.match(name)
        if m is None:
            return None
        key = (name, round(pose[0], 2), round(pose[1], 2), tuple(sorted(goal_kw.items())))
        if key not in self._plans:
            pts = m.instance.points(self.map.size)
            self._plans[key] = self._grid().plan((float(pose[0]), float(pose[1])), pts, **goal_kw)
        return self._plans[key]

    # --- the predicates ----------------------------------------------------------------------
    def find(
        self, name: str, pose: Sequence[float], plan: PlannedPath | None = None, **goal_kw: Any
    ) -> Verdict:
        """``plan``: a plan already made for ``name`` (else one is made with ``goal_kw``)."""
        m = self.match(name)
        if m is None:
            why = f"nothing in the map matches {self.describe(name)!r}"
            return Verdict(False, {"reason": why, "observed": False}, 0.5)
        here = self.at(name, pose)
        if here.value:  # the robot stands there: the path is empty
            return Verdict(
                True,
                {
                    "match": round(m.score, 3),
                    "instance": m.instance.key,
                    "path_m": 0.0,
                    "already_near": True,
                },
                min(1.0, m.score),
            )
        p = plan if plan is not None else self.plan(name, pose, **goal_kw)
        ev: dict[str, Any] = {"match": round(m.score, 3), "instance": m.instance.key}
        if p is None:
            return Verdict(False, {**ev, "reason": "no path to a pose facing it"}, m.score)
        ev.update(
            path_m=round(p.length, 2),
            waypoints=len(p.points),
            goal=[round(p.goal.x, 2), round(p.goal.y, 2), round(p.goal.yaw, 2)],
        )
        return Verdict(True, ev, min(1.0, m.score))

    def at(self, name: str, pose: Sequence[float]) -> Verdict:
        m = self.match(name)
        if m is None:
            return Verdict(False, {"reason": "not in the map", "observed": False}, 0.5)
        pts = m.instance.points(self.map.size)
        # voxel centres lie up to half a voxel inside the surface they saw
        d = max(
            0.0,
            float(np.min(np.hypot(pts[:, 0] - pose[0], pts[:, 1] - pose[1]))) - self.map.size / 2,
        )
        limit = self.at_distance(name) if callable(self.at_distance) else self.at_distance
        return Verdict(d <= limit, {"distance_m": round(d, 2)}, min(1.0, m.score))

    def detected(self, name: str) -> Verdict:
        if self.view_frame is None:
            return Verdict(False, {"reason": "no look since the last move"})
        text = self.describe(name)
        best = None
        for det in self.view:
            score = self._score(text, det)
            if (
                det.pixels >= self.min_pixels
                and score >= self.lookup.threshold
                and (best is None or score > best[0])
            ):
                best = (score, det)
        if best is None:
            return Verdict(False, {"reason": f"no mask matches {text!r} in view"})
        return Verdict(True, {"pixels": best[1].pixels, "match": round(best[0], 3)}, best[0])

    def _score(self, text: str, det: Detection) -> float:
        return self.lookup.similarity(text, det.description, det.feature)
