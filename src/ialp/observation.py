"""What a robot senses and what its skills report: the types a world hands to the planner.

They sit below the augmentation and the planner (which read them) and the worlds (which make
them): :class:`Observation` (camera frames, percepts as :class:`~ialp.facts.Fact` values, the
robot's own bookkeeping, the last skill result) and :class:`SkillResult`, whose failure text
comes only from the vocabulary of what a skill can sense (:data:`FAILURES`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from ialp.errors import ConfigError, UnknownNameError
from ialp.facts import Fact
from ialp.pddl.model import GroundAction, TypedObject

if TYPE_CHECKING:
    import numpy as np

__all__ = [
    "FAILURES",
    "CameraFrame",
    "Observation",
    "SkillResult",
    "describe_failure",
]


@dataclass(frozen=True, eq=False)
class CameraFrame:
    """One camera's images at one instant.

    ``rgb`` is H×W×3 uint8, ``depth`` H×W float32 in metres, ``segmentation`` H×W int32 ids
    with ``labels`` mapping an id to an object name where the world knows it (simulators do;
    a real robot fills it from its segmentation model). ``intrinsics`` is (fx, fy, cx, cy);
    ``pose`` the camera pose in the map frame as (x, y, z, qw, qx, qy, qz), in the optical
    convention (x right, y down, z along the view, as ROS ``*_optical_frame``). A depth of 0
    means no return.
    """

    name: str
    rgb: np.ndarray | None = None
    depth: np.ndarray | None = None
    segmentation: np.ndarray | None = None
    labels: Mapping[int, str] = field(default_factory=dict)
    intrinsics: tuple[float, float, float, float] | None = None
    pose: tuple[float, ...] | None = None
    stamp: float = 0.0

    def point_cloud(self, stride: int = 1) -> np.ndarray:
        """The depth image as points in the map frame (N x 3), every ``stride``-th pixel,
        pixels without a return left out."""
        import numpy as np

        if self.depth is None or self.intrinsics is None or self.pose is None:
            raise ValueError(f"camera {self.name!r} needs depth, intrinsics and pose for points")
        fx, fy, cx, cy = self.intrinsics
        d = self.depth[::stride, ::stride]
        v, u = np.mgrid[0 : self.depth.shape[0] : stride, 0 : self.depth.shape[1] : stride]
        ok = d > 0
        z = d[ok]
        cam = np.stack([(u[ok] + 0.5 - cx) / fx * z, (v[ok] + 0.5 - cy) / fy * z, z], axis=1)
        w, x, y, zq = self.pose[3:7]
        rot = np.array(
            [
                [1 - 2 * (y * y + zq * zq), 2 * (x * y - zq * w), 2 * (x * zq + y * w)],
                [2 * (x * y + zq * w), 1 - 2 * (x * x + zq * zq), 2 * (y * zq - x * w)],
                [2 * (x * zq - y * w), 2 * (y * zq + x * w), 1 - 2 * (x * x + y * y)],
            ]
        )
        return cam @ rot.T + np.asarray(self.pose[:3])

    def png(self) -> bytes:
        """The RGB image as PNG bytes (for a vision-language backend)."""
        if self.rgb is None:
            raise ValueError(f"camera {self.name!r} has no RGB image")
        import io

        import matplotlib.image as mpimg

        buf = io.BytesIO()
        mpimg.imsave(buf, self.rgb, format="png")
        return buf.getvalue()


#: What a skill can report about why it failed: only what the skill itself sensed while
#: trying (its camera, gripper, joints, path planner), never the world's ground truth and never
#: whether a failure was injected. ``about`` names objects among the action's own arguments.
FAILURES: Mapping[str, str] = {
    "not_seen": "the skill's camera did not find {0}",
    "not_in_reach": "the arm could not reach {0} from where the robot stands",
    "too_far": "the robot is not at {0}",
    "not_graspable": "no grasp was found on {0}",
    "grasp_slipped": "the gripper closed but {0} slipped out",
    "gripper_empty": "the gripper holds nothing to put down",
    "gripper_full": "the gripper already holds something",
    "no_path": "no path to {0} was found",
    "blocked": "the motion towards {0} was stopped: something was in the way",
    "no_free_surface": "no free place was found on {0}",
    "not_placed": "{0} did not stay where it was put down",
    "already_there": "the robot is already at {0}",
    "already_seen": "{0} is already in view",
    "already_open": "{0} is already open",
    "already_closed": "{0} is already closed",
    "not_understood": "the robot has no skill for this action",
}


def describe_failure(failure: str, about: tuple[str, ...] = ()) -> str:
    """The canonical text of a failure code (what the planner reads)."""
    if failure not in FAILURES:
        err = UnknownNameError("skill failure", failure, FAILURES)
        err.args = (f"unknown skill failure {failure!r}; accepted: {', '.join(FAILURES)}",)
        raise err
    template = FAILURES[failure]
    if "{0}" in template:
        return template.format(about[0].replace("_", " ") if about else "the object")
    return template


@dataclass(frozen=True)
class SkillResult:
    """What executing one ground action did, as the robot knows it.

    ``failure`` is a code of :data:`FAILURES` (``""`` when ``ok``) and ``about`` the objects
    it concerns (among the action's arguments). ``reason`` is derived from them and is all the
    text a planner reads: a world never puts free text here, so nothing it knows privately
    (the true state, injected faults) can travel to the planner. What the world knows beyond
    that goes to :meth:`World.privileged` and from there only into the trace. ``durations``
    are seconds by phase (``navigation``, ``manipulation``, ``perception``); ``modelled`` says
    they come from a model of the skill (the symbolic world) rather than a clock.
    """

    action: GroundAction
    ok: bool
    failure: str = ""
    about: tuple[str, ...] = ()
    durations: Mapping[str, float] = field(default_factory=dict)
    modelled: bool = False
    ends_episode: bool = False

    def __post_init__(self) -> None:
        if self.ok and self.failure:
            raise ConfigError(f"a successful skill result has a failure ({self.failure!r})")
        if not self.ok and not self.failure:
            raise ConfigError(
                f"a failed skill result needs a failure code; accepted: {', '.join(FAILURES)}"
            )
        if self.failure:
            describe_failure(self.failure, self.about)  # unknown codes fail here
        stray = [a for a in self.about if a not in self.action.args]
        if stray:
            raise ConfigError(
                f"a skill result of {self.action} may only name the action's arguments, "
                f"not {', '.join(stray)}"
            )

    @property
    def reason(self) -> str:
        if self.ok:
            return f"{self.action.name} requested" if self.ends_episode else "done"
        return f"{self.failure}: {describe_failure(self.failure, self.about)}"

    def to_dict(self) -> dict[str, Any]:
        return {
            "action": str(self.action),
            "ok": self.ok,
            "failure": self.failure,
            "about": list(self.about),
            "reason": self.reason,
            "durations": dict(self.durations),
            "modelled": self.modelled,
            "ends_episode": self.ends_episode,
        }


@dataclass(frozen=True)
class Observation:
    """Everything the robot knows at one step, as its sensors and bookkeeping give it.

    ``percepts`` are the outputs of its perception and sensors as :class:`~ialp.facts.Fact`
    values (source ``perception:<mechanism>`` or ``world-sensor:<sensor>``, with evidence and
    confidence); ``frames`` its camera images; ``robot_pose`` where it believes its base is
    (x, y, yaw in the map frame); ``visited`` the places it drove to; ``proprioception`` its
    joint positions and gripper closures by name."""

    step: int
    objects: tuple[TypedObject, ...]
    percepts: tuple[Fact, ...] = ()
    frames: tuple[CameraFrame, ...] = ()
    robot_pose: tuple[float, ...] | None = None
    visited: tuple[str, ...] = ()
    last_result: SkillResult | None = None
    world: str = ""
    proprioception: Mapping[str, float] = field(default_factory=dict)

    def percept(self, predicate: str, args: tuple[str, ...]) -> Fact | None:
        """The latest percept about ``(predicate *args)``, if the robot has one."""
        for p in reversed(self.percepts):
            if p.atom.predicate == predicate and p.atom.args == args:
                return p
        return None

    def frame(self, name: str | None = None) -> CameraFrame | None:
        for f in self.frames:
            if name is None or f.name == name:
                return f
        return None
