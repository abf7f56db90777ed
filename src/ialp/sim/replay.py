"""Executing plans as skills: a plan step by step, or an oracle that replans from the world's
true state after every step.

Neither is a planner figure: the oracle reads the simulator's ground truth and the task's gold
goal. They answer a world's question — can its skills carry a task out — the way a user checks
a scene of their own (``ialp replay``), and how often noisy skills still get there when the
loop replans (``ialp bench sim``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from ialp.observation import SkillResult
from ialp.pddl.logic import holds
from ialp.pddl.model import GroundAction
from ialp.tasks import Task

__all__ = ["ReplayResult", "oracle_loop", "replay_plan"]


@dataclass
class ReplayResult:
    reached: bool
    results: list[SkillResult] = field(default_factory=list)
    replans: int = 0

    @property
    def failed(self) -> int:
        return sum(not r.ok for r in self.results)


def replay_plan(
    world: Any, task: Task, plan: Sequence[GroundAction], *, keep_going: bool = False
) -> ReplayResult:
    """Execute ``plan`` (the world already reset); stop at the first failure unless
    ``keep_going``."""
    out = ReplayResult(False)
    for action in plan:
        res = world.execute(action)
        out.results.append(res)
        if (not res.ok and not keep_going) or action.name in ("stop", "alert"):
            break
        world.observe()
    out.reached = holds(task.goal, world.true_state().atoms)
    return out


def oracle_loop(
    world: Any, task: Task, *, max_steps: int = 30, max_failures: int = 3
) -> ReplayResult:
    """From the world's true state (privileged) plan optimally to the gold goal, execute the
    first action, and again, until the goal holds (then ``stop``), no plan exists or the same
    action failed ``max_failures`` times in a row (then ``alert``)."""
    from ialp.errors import PlannerError
    from ialp.pddl.oracle import Oracle

    bfs = Oracle(task.domain, task.objects, max_states=50_000)
    fd = Oracle(task.domain, task.objects, engine="fast-downward")
    out = ReplayResult(False)
    for _ in range(max_steps):
        truth = world.true_state()
        if holds(task.goal, truth.atoms):
            out.results.append(world.execute(GroundAction("stop")))
            out.reached = True
            return out
        try:
            plan = bfs.plan(truth, task.goal)
        except PlannerError:  # too many states for breadth-first search: Fast Downward
            plan = fd.plan(truth, task.goal)
        if plan is None or not plan.actions:
            out.results.append(world.execute(GroundAction("alert")))
            return out
        out.replans += 1
        res = world.execute(plan.actions[0])
        out.results.append(res)
        tail = out.results[-max_failures:]
        if len(tail) == max_failures and all(not r.ok and r.action == res.action for r in tail):
            out.results.append(world.execute(GroundAction("alert")))
            return out
        world.observe()
    out.reached = holds(task.goal, world.true_state().atoms)
    return out
