"""The contract between ialp and a robot: what it observes and how it executes actions.

A :class:`World` is anything that can be observed and told to execute a ground action: the
symbolic world shipped here, a 3D simulator, or a real robot behind ROS. The planner only ever
sees :class:`Observation` values — camera frames, the robot's own pose and visit record, the
outputs of its perception mechanisms (:class:`Percept`) and the last action's result — never
the world's ground truth. Judging (success, optimal-action rate) reads ground truth through
:meth:`World.true_state`, outside the planner's reach.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

from ialp.pddl.model import GroundAction, State, TypedObject
from ialp.registry import Registry

if TYPE_CHECKING:
    import numpy as np

    from ialp.tasks import Task

__all__ = [
    "WORLDS",
    "CameraFrame",
    "Observation",
    "Percept",
    "SkillResult",
    "World",
]


@dataclass(frozen=True, eq=False)
class CameraFrame:
    """One camera's images at one instant.

    ``rgb`` is H×W×3 uint8, ``depth`` H×W float32 in metres, ``segmentation`` H×W int32 ids
    with ``labels`` mapping an id to an object name where the world knows it (simulators do;
    a real robot fills it from its segmentation model). ``intrinsics`` is (fx, fy, cx, cy);
    ``pose`` the camera pose in the map frame as (x, y, z, qw, qx, qy, qz).
    """

    name: str
    rgb: np.ndarray | None = None
    depth: np.ndarray | None = None
    segmentation: np.ndarray | None = None
    labels: Mapping[int, str] = field(default_factory=dict)
    intrinsics: tuple[float, float, float, float] | None = None
    pose: tuple[float, ...] | None = None
    stamp: float = 0.0

    def png(self) -> bytes:
        """The RGB image as PNG bytes (for a vision-language backend)."""
        if self.rgb is None:
            raise ValueError(f"camera {self.name!r} has no RGB image")
        import io

        import matplotlib.image as mpimg

        buf = io.BytesIO()
        mpimg.imsave(buf, self.rgb, format="png")
        return buf.getvalue()


@dataclass(frozen=True)
class Percept:
    """One output of a perception mechanism about one predicate instance.

    ``mechanism`` names what produced it (``proximity``, ``segmentation``, ``grasp-sampler``,
    ``reachability-map``, ``placement``, ``path-planner``, ``gripper``...). ``evidence`` is
    JSON-compatible: a path length, a grasp count, a reachability score, a release point.
    """

    predicate: str
    args: tuple[str, ...]
    value: bool
    mechanism: str
    evidence: Mapping[str, Any] = field(default_factory=dict)
    confidence: float = 1.0

    def key(self) -> tuple[str, tuple[str, ...]]:
        return (self.predicate, self.args)


@dataclass(frozen=True)
class SkillResult:
    """What executing one ground action did. ``durations`` are seconds by phase
    (``navigation``, ``manipulation``, ``perception``); ``modelled`` says they come from a
    model of the skill (the symbolic world) rather than a clock on a robot or simulator."""

    action: GroundAction
    ok: bool
    reason: str = ""
    durations: Mapping[str, float] = field(default_factory=dict)
    modelled: bool = False
    ends_episode: bool = False

    def to_dict(self) -> dict[str, Any]:
        return {
            "action": str(self.action),
            "ok": self.ok,
            "reason": self.reason,
            "durations": dict(self.durations),
            "modelled": self.modelled,
            "ends_episode": self.ends_episode,
        }


@dataclass(frozen=True)
class Observation:
    """Everything the robot knows at one step, as its sensors and bookkeeping give it."""

    step: int
    objects: tuple[TypedObject, ...]
    percepts: tuple[Percept, ...] = ()
    frames: tuple[CameraFrame, ...] = ()
    robot_pose: tuple[float, ...] | None = None
    visited: tuple[str, ...] = ()
    last_result: SkillResult | None = None
    world: str = ""

    def percept(self, predicate: str, args: tuple[str, ...]) -> Percept | None:
        """The latest percept about ``(predicate *args)``, if the robot has one."""
        for p in reversed(self.percepts):
            if p.predicate == predicate and p.args == args:
                return p
        return None

    def frame(self, name: str | None = None) -> CameraFrame | None:
        for f in self.frames:
            if name is None or f.name == name:
                return f
        return None


@runtime_checkable
class World(Protocol):
    """A robot and its surroundings, simulated or real."""

    name: str

    def reset(self, task: Task, *, seed: int | None = None) -> Observation:
        """Start ``task`` from its initial situation and return the first observation."""
        ...

    def observe(self) -> Observation:
        """Sense the current situation."""
        ...

    def execute(self, action: GroundAction) -> SkillResult:
        """Run the skill of ``action``; never raises for a failed skill (``ok=False``)."""
        ...

    def true_state(self) -> State:
        """Ground truth, for judging only (a real robot may raise NotImplementedError)."""
        ...

    def close(self) -> None: ...


WORLDS: Registry[World] = Registry("world")
