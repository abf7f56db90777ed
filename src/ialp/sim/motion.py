"""What the simulated robot's skills share: its speeds, its arm's tuck pose, how a held
object is attached, and the exception a skill raises with what it sensed."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

__all__ = [
    "BASE_SPEED",
    "GRIPPER_SECONDS",
    "HEAD_SPEED",
    "INJECTED",
    "JOINT_SPEED",
    "SCAN_SECONDS",
    "TURN_SPEED",
]

#: Speeds the durations are computed from (TIAGo's nominal limits).
BASE_SPEED = 0.5  # m/s
TURN_SPEED = 0.8  # rad/s
JOINT_SPEED = 0.9  # rad/s (arm), m/s for the torso lift
HEAD_SPEED = 1.5  # rad/s
GRIPPER_SECONDS = 1.5
SCAN_SECONDS = 1.0  # capture and segment, after the head moved

_ARM_TUCK = (0.2, -1.34, -0.2, 1.94, -1.57, 1.37, 0.0)
_REACH = (0.62, -0.15)  # where the right hand works best, in the base frame (x ahead, y left)


#: What an interrupted skill senses (``SimConfig.failures``): the same codes as a real fault.
INJECTED: dict[str, str] = {
    "move": "blocked",
    "adjust": "blocked",
    "scan": "not_seen",
    "grasp": "grasp_slipped",
    "place": "not_placed",
    "insert": "not_placed",
    "lift": "not_placed",
    "pull": "grasp_slipped",
    "push": "blocked",
    "rotate": "grasp_slipped",
    "reach": "not_in_reach",
}


@dataclass
class _Held:
    obj: str
    arms: tuple[str, ...]
    rel: np.ndarray  # 4x4 object pose in the first arm's hand frame
    hand_rot: dict[str, np.ndarray] = field(default_factory=dict)  # arm -> rotation, base frame


class _SkillFailure(Exception):
    def __init__(self, code: str, about: tuple[str, ...], why: str, durations: Mapping[str, float]):
        super().__init__(why)
        self.code = code
        self.about = about
        self.why = why
        self.durations = dict(durations)
