"""Worlds: what ialp observes and acts on (the symbolic world here; 3D simulators and robots
implement the same :class:`~ialp.world.base.World` protocol)."""

from ialp.world.base import WORLDS, CameraFrame, Observation, Percept, SkillResult, World
from ialp.world.symbolic import SymbolicWorld, SymbolicWorldConfig

__all__ = [
    "WORLDS",
    "CameraFrame",
    "Observation",
    "Percept",
    "SkillResult",
    "SymbolicWorld",
    "SymbolicWorldConfig",
    "World",
]
