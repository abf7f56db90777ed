"""The loop over the symbolic world, with a planner double that follows a fixed plan."""

from __future__ import annotations

from ialp.llm import Usage
from ialp.loop import run_episode
from ialp.pddl import GroundAction
from ialp.planner import Decision
from ialp.tasks import get_task
from ialp.trace import read_trace
from ialp.world import SymbolicWorld, SymbolicWorldConfig


class PlanFollower:
    """Test double: replays a plan, one action per step (no LLM, no augmentation)."""

    def __init__(self, plan):
        self.plan = list(plan)
        self.results = []

    def reset(self, instruction, observation):
        self.i = 0

    def get_action(self, observation):
        a = self.plan[min(self.i, len(self.plan) - 1)]
        return Decision(a, "scripted", (), 1, "(define (problem p))", usage=Usage(calls=1))

    def update(self, result):
        self.results.append(result)
        if result.ok:
            self.i += 1


def test_episode_succeeds_and_trace_has_header_steps_result(tmp_path):
    t = get_task("insert_book")
    trace = tmp_path / "e.jsonl"
    res = run_episode(SymbolicWorld(), PlanFollower(t.reference_plan), t, trace_path=trace)
    assert res.success and res.ended_by == "stop" and res.steps == len(t.reference_plan)
    recs = list(read_trace(trace))
    assert recs[0]["kind"] == "episode" and recs[-1]["kind"] == "result"
    steps = [r for r in recs if r["kind"] == "step"]
    assert [s["decision"]["action"] for s in steps] == [str(a) for a in t.reference_plan]
    assert steps[0]["outcome"]["ok"] and steps[0]["observation"]["percepts"] > 0
    assert res.durations["navigation"] > 0 and res.durations["manipulation"] > 0


def test_failures_are_retried_and_step_limit_ends_episode():
    t = get_task("take_jacket")
    world = SymbolicWorld(SymbolicWorldConfig(skill_failure=0.5))
    res = run_episode(world, PlanFollower(t.reference_plan), t, seed=2, max_steps=30)
    assert res.failed_skills > 0 and res.success
    short = run_episode(world, PlanFollower(t.reference_plan), t, seed=2, max_steps=2)
    assert short.ended_by == "step-limit" and not short.success


def test_success_is_judged_on_truth_not_on_stop():
    t = get_task("place_box")
    res = run_episode(SymbolicWorld(), PlanFollower([GroundAction("stop")]), t)
    assert res.ended_by == "stop" and not res.success and not res.goal_reached
