"""Worlds: what ialp observes and acts on (the symbolic world here; 3D simulators and robots
implement the same :class:`~ialp.world.base.World` protocol)."""

from ialp.facts import Fact
from ialp.world.base import (
    FAILURES,
    WORLDS,
    CameraFrame,
    Observation,
    SkillResult,
    World,
    describe_failure,
    privileged,
)
from ialp.world.symbolic import SymbolicWorld, SymbolicWorldConfig

__all__ = [
    "FAILURES",
    "WORLDS",
    "CameraFrame",
    "Fact",
    "Observation",
    "SkillResult",
    "SymbolicWorld",
    "SymbolicWorldConfig",
    "World",
    "describe_failure",
    "privileged",
]
