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

# The worlds shipped with ialp, registered in this one place; factories are imported lazily,
# so a world with heavy dependencies costs nothing until it is made.
WORLDS.register(
    "symbolic",
    "ialp.world.symbolic:make_symbolic_world",
    summary="the domain's semantics as physics, with seeded skill failures and percept noise",
)
WORLDS.register(
    "sim",
    "ialp.sim.world:make_sim_world",
    summary="a MuJoCo room with TIAGo++: head RGB-D camera, kinematic skills, physics for objects",
)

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
