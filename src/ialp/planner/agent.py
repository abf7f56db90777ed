"""The IALP planner for people who run their own loop: ``reset``, ``get_action``, ``update``.

>>> planner = IALPPlanner(backend, room_domain())          # doctest: +SKIP
>>> planner.reset(instruction, world.reset(task))           # doctest: +SKIP
>>> decision = planner.get_action(world.observe())          # doctest: +SKIP
>>> planner.update(world.execute(decision.action))          # doctest: +SKIP
"""

from __future__ import annotations

from dataclasses import replace

from ialp.augment.augmenter import AugmentConfig, Augmenter
from ialp.augment.context import PlanningContext
from ialp.llm import Backend
from ialp.observation import Observation, SkillResult
from ialp.pddl.model import Domain, GroundAction, State
from ialp.planner.config import PlannerConfig
from ialp.planner.decision import Decision
from ialp.planner.examples import worked_examples
from ialp.planner.selector import ActionSelector

__all__ = ["IALPPlanner"]


class IALPPlanner:
    """Instruction augmentation + the action selector, step by step."""

    def __init__(
        self,
        backend: Backend | None,
        domain: Domain,
        config: PlannerConfig,
        augment: AugmentConfig | None = None,
        *,
        vlm: Backend | None = None,
        matcher: object = None,
        task_name: str = "",
        max_failures: int = 2,
        avoid_cycles: bool = True,
    ):
        """``max_failures``: after that many failures in a row an action is refused until
        another succeeds. ``avoid_cycles``: an action that succeeded from a believed state is
        refused when the robot is back in exactly that state (it led round a loop)."""
        self.backend = backend
        self.domain = domain
        self.config = config
        self.task_name = task_name
        self.augmenter = Augmenter(backend, domain, augment, vlm=vlm, matcher=matcher)  # type: ignore[arg-type]
        self.selector = ActionSelector(backend, config)
        self._last_ctx: PlanningContext | None = None
        self._last_action: GroundAction | None = None
        self.max_failures = max_failures
        self._failures: dict[GroundAction, int] = {}
        self._blocked: set[GroundAction] = set()
        self.avoid_cycles = avoid_cycles
        self._done_from: dict[State, set[GroundAction]] = {}

    def reset(self, instruction: str, observation: Observation) -> None:
        self.augmenter.reset(instruction, observation)
        examples = worked_examples(self.task_name or instruction, self.config.examples)
        examples = tuple(e for e in examples if e.instruction != instruction)
        self.selector = ActionSelector(self.backend, self.config, examples=examples)
        self._last_ctx = None
        self._last_action = None
        self._failures.clear()
        self._blocked.clear()
        self._done_from.clear()

    def get_action(self, observation: Observation) -> Decision:
        aug = self.augmenter.build(observation)
        if aug.context is None:
            return Decision(
                action=GroundAction("alert"),
                reason=f"alert: no goal: {aug.goal_error}",
                candidates=(),
                rounds=0,
                problem="",
                usage=aug.usage,
                seconds=aug.seconds,
                config=self.config.label(),
                augment=aug.record,
            )
        ctx = aug.context
        if self._blocked:
            ctx = replace(ctx, blocked=frozenset(self._blocked))
        if self.avoid_cycles and ctx.state in self._done_from:
            ctx = replace(ctx, revisits=frozenset(self._done_from[ctx.state]))
        d = self.selector.decide(ctx)
        self._last_ctx = ctx
        self._last_action = d.action
        return replace(
            d,
            usage=d.usage + aug.usage,
            facts=aug.facts,
            augment=aug.record,
        )

    def update(self, result: SkillResult) -> None:
        before = self._last_ctx.state if self._last_ctx else None
        self.augmenter.update(result.action, result, before)
        # an action that failed ``max_failures`` times in a row is refused by the gate until
        # something else succeeds (the world may know what the belief does not)
        if result.ok:
            self._failures.clear()
            self._blocked.clear()
            if before is not None and result.action.name not in ("stop", "alert"):
                self._done_from.setdefault(before, set()).add(result.action)
        else:
            n = self._failures.get(result.action, 0) + 1
            self._failures[result.action] = n
            if n >= self.max_failures:
                self._blocked.add(result.action)
