"""The planners that choose without an LLM, read beside every LLM figure: ``classical``
(the oracle on the believed problem, an LLM+P-style baseline), ``uniform`` (a seeded uniform
choice among the actions the gate lets through) and ``heuristic`` (``stop`` when the gate
offers it, else the gate-passing action with the lowest h_add after it; ``alert`` when the goal
is relaxed-unreachable). Each is a function ``(config, context, t0) -> Decision``.
"""

from __future__ import annotations

import hashlib
import math
import random
from collections.abc import Callable

from ialp.augment.context import PlanningContext
from ialp.errors import IalpError
from ialp.llm import Usage
from ialp.pddl.model import GroundAction
from ialp.pddl.oracle import Oracle
from ialp.pddl.semantics import semantics_for
from ialp.planner.config import PlannerConfig
from ialp.planner.decision import Candidate, Decision, finish
from ialp.planner.gate import SPECIAL as SPECIAL_ACTIONS
from ialp.planner.gate import FeasibilityGate
from ialp.planner.heuristic import h_add

__all__ = ["BASELINES", "classical_decision", "null_decision"]


def null_decision(cfg: PlannerConfig, ctx: PlanningContext, t0: float) -> Decision:
    """The ``uniform`` and ``heuristic`` baselines: the same gate, no LLM."""
    problem = ctx.problem_text()
    sem = semantics_for(ctx.domain, tuple(sorted(set(ctx.objects))))
    gate = FeasibilityGate(sem, True, cfg.stop_needs_goal, cfg.reject_noop)
    options = gate.passing(ctx.state, ctx.goal, ctx.blocked, ctx.revisits)
    # seeded by the decision's own input, so a resumed benchmark makes the same choice
    digest = hashlib.blake2b(f"{cfg.seed}|{ctx.last}|{problem}".encode(), digest_size=8).digest()
    rng = random.Random(int.from_bytes(digest, "little"))
    hs: dict[GroundAction, float] = {}
    if cfg.variant == "uniform":
        action = rng.choice(options)
        why = f"uniform choice among {len(options)} gate-passing action(s)"
    else:
        stop = GroundAction("stop")
        movers = [a for a in options if a.name not in SPECIAL_ACTIONS]
        for a in movers:
            hs[a] = h_add(sem, sem.apply(ctx.state, a, check=False), ctx.goal)
        best = min(hs.values(), default=math.inf)
        if stop in options:
            action, why = stop, "the gate offers stop: the goal holds"
        elif math.isinf(best) or math.isinf(h_add(sem, ctx.state, ctx.goal)):
            action, why = GroundAction("alert"), "h_add is infinite: goal unreachable"
        else:
            ties = [a for a in movers if hs[a] == best]
            action = rng.choice(ties)
            why = f"lowest h_add after the action ({best:g}) among {len(ties)} tie(s)"
    cands = [
        Candidate(
            str(a), a, 0.0, 0, "null", 0, "ok",
            score=-hs.get(a, 0.0) if not math.isinf(hs.get(a, 0.0)) else -math.inf,
            components={"h": hs[a]} if a in hs else {},
        )
        for a in options
    ]  # fmt: skip
    return finish(action, why, cands, 1, problem, Usage(), t0, cfg.label())


def classical_decision(cfg: PlannerConfig, ctx: PlanningContext, t0: float) -> Decision:
    problem = ctx.problem_text()
    try:
        plan = Oracle(ctx.domain, ctx.objects).plan(ctx.state, ctx.goal)
    except IalpError as e:  # a search space too large for breadth-first search
        if "gave up" not in str(e):
            raise
        plan = Oracle(ctx.domain, ctx.objects, engine="fast-downward").plan(ctx.state, ctx.goal)
    if plan is None:
        action, why = GroundAction("alert"), "classical planner: the goal is unreachable"
    elif not plan.actions:
        action, why = GroundAction("stop"), "classical planner: the goal holds"
    else:
        action, why = plan.actions[0], f"first action of an optimal {len(plan)}-step plan"
    cand = Candidate(str(action), action, 0.0, 0, "oracle", 0, "ok", why, score=0.0)
    return finish(action, why, [cand], 1, problem, Usage(), t0, cfg.label())


#: The baseline of each variant that needs no LLM.
BASELINES: dict[str, Callable[[PlannerConfig, PlanningContext, float], Decision]] = {
    "classical": classical_decision,
    "uniform": null_decision,
    "heuristic": null_decision,
}
