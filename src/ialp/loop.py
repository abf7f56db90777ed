"""The closed loop: observe, decide, execute, record — until stop, alert or a step limit.

The loop is a thin driver over a :class:`~ialp.world.World` and a planner with the
``reset`` / ``get_action`` / ``update`` contract (:class:`ialp.planner.agent.IALPPlanner`).
Success is judged on the world's true state against the task's gold goal — never against the
goal the LLM wrote.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

from ialp.llm import Usage
from ialp.pddl.logic import holds
from ialp.planner import Decision
from ialp.tasks import Task
from ialp.trace import StepRecord, TraceWriter
from ialp.world.base import Observation, SkillResult, World, privileged

__all__ = ["EpisodeResult", "Planner", "run_episode"]


class Planner(Protocol):
    def reset(self, task_instruction: str, observation: Observation) -> None: ...

    def get_action(self, observation: Observation) -> Decision: ...

    def update(self, result: SkillResult) -> None: ...


@dataclass(frozen=True)
class EpisodeResult:
    task: str
    success: bool
    goal_reached: bool
    ended_by: str  # stop | alert | step-limit
    steps: int
    llm_calls: int
    prompt_tokens: int
    cached_tokens: int
    completion_tokens: int
    planning_s: float
    planning_step_s: tuple[float, ...]
    durations: dict[str, float] = field(default_factory=dict)
    failed_skills: int = 0
    trace: str = ""
    actions: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        from dataclasses import asdict

        return {"kind": "result", **asdict(self)}


def _observation_summary(obs: Observation) -> dict[str, Any]:
    return {
        "step": obs.step,
        "world": obs.world,
        "objects": [str(o) for o in obs.objects],
        "visited": list(obs.visited),
        "robot_pose": None if obs.robot_pose is None else [round(v, 4) for v in obs.robot_pose],
        "proprioception": dict(obs.proprioception),
        "frames": [
            {
                "name": f.name,
                "rgb": None if f.rgb is None else list(f.rgb.shape),
                "depth": None if f.depth is None else list(f.depth.shape),
                "segmentation": None if f.segmentation is None else list(f.segmentation.shape),
            }
            for f in obs.frames
        ],
        "percepts": len(obs.percepts),
        "last_result": None if obs.last_result is None else obs.last_result.to_dict(),
    }


def run_episode(
    world: World,
    planner: Planner,
    task: Task,
    *,
    max_steps: int = 25,
    seed: int = 0,
    trace_path: str | Path | None = None,
    on_step: Callable[[int, Decision, SkillResult], None] | None = None,
    header: dict[str, Any] | None = None,
) -> EpisodeResult:
    """Run one episode of ``task`` in ``world`` with ``planner``."""
    writer = TraceWriter(trace_path) if trace_path else None
    try:
        if writer:
            writer.write(
                {
                    "kind": "episode",
                    "schema": "ialp.trace/1",
                    "task": task.name,
                    "instruction": task.instruction,
                    "world": world.name,
                    "seed": seed,
                    "max_steps": max_steps,
                    **(header or {}),
                }
            )
        obs = world.reset(task, seed=seed)
        planner.reset(task.instruction, obs)
        usage = Usage()
        failed = 0
        plan_times: list[float] = []
        durations: dict[str, float] = {}
        actions: list[str] = []
        ended_by = "step-limit"
        step = 0
        for step in range(1, max_steps + 1):
            t0 = time.perf_counter()
            decision = planner.get_action(obs)
            t_plan = time.perf_counter() - t0
            plan_times.append(t_plan)
            t1 = time.perf_counter()
            result = world.execute(decision.action)
            t_skill = time.perf_counter() - t1
            planner.update(result)
            actions.append(str(decision.action))
            usage += decision.usage
            for k, v in result.durations.items():
                durations[k] = durations.get(k, 0.0) + v
            if not result.ok:
                failed += 1
            if writer:
                writer.step(
                    StepRecord(
                        step=step,
                        observation=_observation_summary(obs),
                        facts=tuple(f.to_dict() for f in decision.facts),
                        problem=decision.problem,
                        decision=decision.to_dict(),
                        outcome=result.to_dict(),
                        timings={
                            "planning_s": t_plan,
                            "llm_s": decision.seconds,
                            "augment_s": float(decision.augment.get("seconds", 0.0)),
                            "skill_wall_s": t_skill,
                        },
                        tokens={k: v for k, v in decision.usage.to_dict().items() if k != "calls"},
                        llm_calls=decision.llm_calls,
                        augment=decision.augment,
                        privileged=privileged(world),
                    )
                )
            if on_step:
                on_step(step, decision, result)
            if decision.action.name in ("stop", "alert"):
                ended_by = decision.action.name
                break
            obs = world.observe()
        truth = world.true_state()
        reached = holds(task.goal, truth.atoms)
        res = EpisodeResult(
            task=task.name,
            success=reached and ended_by == "stop",
            goal_reached=reached,
            ended_by=ended_by,
            steps=step,
            llm_calls=usage.calls,
            prompt_tokens=usage.prompt,
            cached_tokens=usage.cached,
            completion_tokens=usage.completion,
            planning_s=sum(plan_times),
            planning_step_s=tuple(plan_times),
            durations=durations,
            failed_skills=failed,
            trace=str(trace_path or ""),
            actions=tuple(actions),
        )
        if writer:
            writer.write(res.to_dict())
        return res
    finally:
        if writer:
            writer.close()
