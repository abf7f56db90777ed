"""The contract between ialp and a robot: what it observes and how it executes actions.

A :class:`World` is anything that can be observed and told to execute a ground action: the
symbolic world shipped here, a 3D simulator, or a real robot behind ROS. The planner only ever
sees :class:`Observation` values — camera frames, the robot's own pose and visit record, the
outputs of its perception mechanisms (:class:`~ialp.facts.Fact` values) and the last action's
result — never the world's ground truth. Those types live in :mod:`ialp.observation`, below
the augmentation and the planner; they are re-exported here for world authors. Judging
(success, optimal-action rate) reads ground truth through :meth:`World.true_state`, outside the
planner's reach.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

from ialp.observation import FAILURES, CameraFrame, Observation, SkillResult, describe_failure
from ialp.pddl.model import GroundAction, State
from ialp.registry import Registry

if TYPE_CHECKING:
    from ialp.tasks import Task

__all__ = [
    "FAILURES",
    "WORLDS",
    "CameraFrame",
    "Observation",
    "SkillResult",
    "World",
    "describe_failure",
    "privileged",
]


@runtime_checkable
class World(Protocol):
    """A robot and its surroundings, simulated or real."""

    name: str

    def reset(
        self,
        task: Task,
        *,
        seed: int | None = None,
        scene: str | None = None,
        options: Mapping[str, Any] | None = None,
    ) -> Observation:
        """Start ``task`` from its initial situation and return the first observation.

        ``scene`` names the scene to load where the world has several (a simulator's rooms;
        ``None``: the task's own); ``options`` are this world's per-episode settings (the
        symbolic world's failure and noise probabilities, a simulator's camera size...). A
        world refuses a scene or an option it does not know with a clear error."""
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


def privileged(world: object) -> dict[str, Any]:
    """What ``world`` knows about its last step that the robot does not (the true reason of a
    refusal, injected faults, flipped percepts), for the trace's ``privileged`` field only.

    Worlds may implement ``privileged() -> Mapping``; a real robot has nothing to say here.
    The loop never passes it to the planner."""
    fn = getattr(world, "privileged", None)
    return dict(fn()) if callable(fn) else {}


WORLDS: Registry[World] = Registry("world")
