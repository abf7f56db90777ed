"""The LLM planner: K candidates scored by token log-probability, behind a feasibility gate.

:class:`ActionSelector` makes one decision from a :class:`~ialp.augment.PlanningContext` (the
state the robot believes, the goal, the objects, the instruction and the last action). It is
what the paper's ablation exercises; the variants that need no LLM are in
:mod:`ialp.planner.baselines`. :class:`ialp.planner.agent.IALPPlanner` wraps it with
instruction augmentation into the ``get_action(observation)`` / ``update(result)`` pair.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Sequence
from dataclasses import replace

from ialp.augment.context import PlanningContext
from ialp.errors import ConfigError
from ialp.llm import Backend, Message, Usage
from ialp.llm.base import derive_seed
from ialp.pddl.logic import atoms_of
from ialp.pddl.model import GroundAction
from ialp.pddl.semantics import semantics_for
from ialp.planner.baselines import BASELINES
from ialp.planner.config import NULL_VARIANTS, PlannerConfig
from ialp.planner.decision import Candidate, Decision, finish, read_action
from ialp.planner.gate import SPECIAL as SPECIAL_ACTIONS
from ialp.planner.gate import FeasibilityGate
from ialp.planner.grammar import action_grammar
from ialp.planner.heuristic import h_add
from ialp.planner.prompts import PlannerPrompt, WorkedExample, feedback_message

__all__ = ["ActionSelector"]

log = logging.getLogger(__name__)

ALERT_PENALTY = 3.0  # h_add units: alerting is worse than an action that stands still
DEAD_END_GAP = 10.0  # h_add units for a successor from which the goal is relaxed-unreachable


class ActionSelector:
    """Makes one planning decision (see the module docstring)."""

    def __init__(
        self,
        backend: Backend | None,
        config: PlannerConfig,
        *,
        examples: Sequence[WorkedExample] = (),
    ):
        if backend is None and config.variant not in NULL_VARIANTS:
            raise ConfigError(f"planner variant {config.variant!r} needs an LLM backend")
        self.backend = backend
        self.config = config
        self.examples = tuple(examples[: config.examples])
        self._calls = 0
        self._usage = Usage()

    # --- the decision ---
    def decide(self, ctx: PlanningContext) -> Decision:
        t0 = time.perf_counter()
        cfg = self.config
        self._calls += 1
        if cfg.variant in BASELINES:
            return BASELINES[cfg.variant](cfg, ctx, t0)
        # the feasibility (grounding) predicates of the domain, hidden by ``no-feasibility``
        hidden = (
            frozenset(ctx.domain.with_role("grounding"))
            if cfg.variant == "no-feasibility"
            else frozenset()
        )
        problem = ctx.problem_text(hidden)
        sem = semantics_for(ctx.domain, tuple(sorted(set(ctx.objects))))
        if cfg.variant == "no-feasibility":
            # the planner knows no feasibility predicates: nothing can be checked but form
            gate = FeasibilityGate(sem, False, False, False)
        else:
            gate = FeasibilityGate(sem, True, cfg.stop_needs_goal, cfg.reject_noop)
        prompt = PlannerPrompt(ctx.domain, cfg.style, self.examples)
        chat = prompt.step(ctx.instruction, ctx.last, problem)
        self._usage = Usage()
        if cfg.selection == "exhaustive":
            cands = self._exhaustive(ctx, gate, chat)
            return self._select(ctx, cands, 1, problem, t0, gate)
        all_cands: list[Candidate] = []
        for rnd in range(cfg.max_rounds):
            cands = self._sample(ctx, gate, chat, rnd)
            all_cands.extend(cands)
            if any(c.passed for c in cands):
                return self._select(ctx, all_cands, rnd + 1, problem, t0, gate)
            rejected = [(c.text.strip() or "(empty answer)", c.reason) for c in cands]
            first = cands[0].text.strip() or "(empty answer)"
            chat = (
                *chat,
                Message("assistant", first),
                Message("user", feedback_message(_dedupe(rejected))),
            )
        return self._finish(
            GroundAction("alert"),
            f"alert: no candidate passed the gate in {cfg.max_rounds} rounds",
            all_cands,
            cfg.max_rounds,
            problem,
            t0,
        )

    # --- candidate generation ---
    def _sample(
        self,
        ctx: PlanningContext,
        gate: FeasibilityGate,
        chat: tuple[Message, ...],
        rnd: int,
    ) -> list[Candidate]:
        cfg = self.config
        grammar = action_grammar(ctx.domain, ctx.objects) if cfg.constrained else None
        comps = self.backend.generate(  # type: ignore[union-attr]
            chat,
            n=cfg.k,
            max_tokens=cfg.max_tokens,
            temperature=cfg.temperature,
            stop=("\n",),
            grammar=grammar,
            seed=derive_seed(cfg.seed, self._calls, rnd),
        )
        self._usage += Usage.of_call(comps)
        out = []
        for c in comps:
            toks = tuple((t.token, t.logprob) for t in c.tokens)
            if not c.complete:
                out.append(
                    Candidate(
                        c.text, None, c.logprob, len(c.tokens), "sample", rnd,
                        "unparseable", c.issue or "incomplete answer", tokens=toks,
                    )
                )  # fmt: skip
                continue
            action, err = read_action(c.text, ctx.domain, ctx.objects)
            if action is None:
                out.append(
                    Candidate(
                        c.text, None, c.logprob, len(c.tokens), "sample", rnd,
                        "unparseable", err, tokens=toks,
                    )
                )  # fmt: skip
                continue
            v = gate.judge(ctx.state, ctx.goal, action, ctx.blocked, ctx.revisits)
            out.append(
                Candidate(
                    c.text, action, c.logprob, len(c.tokens), "sample", rnd,
                    v.code, v.reason, tokens=toks,
                )
            )  # fmt: skip
        return out

    def _exhaustive(
        self,
        ctx: PlanningContext,
        gate: FeasibilityGate,
        chat: tuple[Message, ...],
    ) -> list[Candidate]:
        if gate.check_preconditions:
            options = gate.passing(ctx.state, ctx.goal, ctx.blocked, ctx.revisits)
        else:  # nothing to check: every well-formed action is an option
            options = [*gate.semantics.ground_actions]
        texts = [str(a) for a in options]
        scored = self.backend.score(chat, texts)  # type: ignore[union-attr]
        self._usage += Usage.of_call(scored)
        out = []
        for a, s in zip(options, scored, strict=True):
            out.append(
                Candidate(
                    s.text, a, s.logprob, s.n_tokens, "score", 0, "ok",
                    tokens=tuple((t.token, t.logprob) for t in s.tokens),
                )
            )  # fmt: skip
        return out

    # --- selection ---
    def _select(
        self,
        ctx: PlanningContext,
        cands: list[Candidate],
        rounds: int,
        problem: str,
        t0: float,
        gate: FeasibilityGate,
    ) -> Decision:
        cfg = self.config
        hs = self._goal_distances(ctx, cands, gate) if cfg.score == "saycan" else {}
        scored = [self._score(ctx, c, hs) if c.passed else c for c in cands]
        passed = [c for c in scored if c.passed]
        if not passed:
            return self._finish(
                GroundAction("alert"), "alert: nothing passed the gate", scored, rounds,
                problem, t0,
            )  # fmt: skip
        if cfg.variant == "no-optimal-selection":
            best = passed[0]
            why = "first candidate that passed the gate (no optimal selection)"
        else:
            best = max(passed, key=lambda c: c.score)
            why = f"highest {cfg.score} among {len(passed)} candidate(s) that passed the gate"
        action = best.action or GroundAction("alert")  # a passed candidate is always parsed
        return self._finish(action, why, scored, rounds, problem, t0)

    def _goal_distances(
        self, ctx: PlanningContext, cands: Sequence[Candidate], gate: FeasibilityGate
    ) -> dict[GroundAction, float]:
        """h_add of the state after each passing candidate (``stop``: 0; ``alert``: 0 when
        no progress is possible, else a little worse than standing still)."""
        sem = gate.semantics
        h_now = h_add(sem, ctx.state, ctx.goal)
        out: dict[GroundAction, float] = {}
        for c in cands:
            a = c.action
            if not c.passed or a is None or a in out:
                continue
            if a.name == "stop":
                out[a] = 0.0
            elif a.name == "alert":
                out[a] = 0.0 if math.isinf(h_now) else h_now + ALERT_PENALTY
            else:
                out[a] = h_add(sem, sem.apply(ctx.state, a, check=False), ctx.goal)
        return out

    def _score(
        self, ctx: PlanningContext, c: Candidate, hs: dict[GroundAction, float]
    ) -> Candidate:
        cfg = self.config
        if cfg.score == "logprob":
            return replace(c, score=c.logprob)
        if cfg.score == "mean-logprob":
            return replace(c, score=c.logprob / max(1, c.n_tokens))
        # SayCan's product form, in logs: log p_llm + log feasibility + log progress, where
        # progress = exp(-weight * (h(after a) - best h among the candidates)) in (0, 1]
        best = min(hs.values(), default=0.0)
        h = hs.get(c.action, math.inf) if c.action is not None else math.inf
        gap = DEAD_END_GAP if math.isinf(h) else h - (0.0 if math.isinf(best) else best)
        progress = math.exp(-cfg.progress_weight * max(0.0, gap))
        feas = self._feasibility(ctx, c.action)
        total = c.logprob + math.log(feas) + math.log(progress)
        return replace(
            c,
            score=total,
            components={"p_llm": c.prob, "feasibility": feas, "progress": progress, "h": h},
        )

    @staticmethod
    def _feasibility(ctx: PlanningContext, action: GroundAction | None) -> float:
        """The product of the confidences of the true atoms the action's precondition
        mentions (1.0 for facts without one, and for ``stop``/``alert``)."""
        if action is None or action.name in SPECIAL_ACTIONS or not ctx.confidence:
            return 1.0
        sem = semantics_for(ctx.domain, tuple(sorted(set(ctx.objects))))
        pre = sem.info(action).precondition
        feas = 1.0
        for atom in atoms_of(pre):
            if atom in ctx.state.atoms:
                feas *= ctx.confidence.get(atom, 1.0)
        return max(feas, 1e-12)

    # --- bookkeeping ---
    def _finish(
        self,
        action: GroundAction,
        reason: str,
        cands: Sequence[Candidate],
        rounds: int,
        problem: str,
        t0: float,
    ) -> Decision:
        return finish(action, reason, cands, rounds, problem, self._usage, t0, self.config.label())


def _dedupe(items: list[tuple[str, str]]) -> list[tuple[str, str]]:
    seen = set()
    out = []
    for it in items:
        if it not in seen:
            seen.add(it)
            out.append(it)
    return out
