"""The LLM planner: K candidates scored by token log-probability, behind a feasibility gate.

:class:`ActionSelector` makes one decision from a :class:`PlanningContext` (the state the robot
believes, the goal, the objects, the instruction and the last action). It is what the paper's
ablation exercises. :class:`ialp.planner.agent.IALPPlanner` wraps it with instruction
augmentation into the ``get_action(observation)`` / ``update(result)`` pair.
"""

from __future__ import annotations

import hashlib
import logging
import math
import random
import re
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

from ialp.augment.context import PlanningContext
from ialp.errors import ConfigError, IalpError, UnknownNameError
from ialp.llm import Backend, Completion, Message
from ialp.llm.base import derive_seed
from ialp.pddl.logic import atoms_of
from ialp.pddl.model import Domain, GroundAction, TypedObject
from ialp.pddl.oracle import Oracle
from ialp.pddl.semantics import semantics_for
from ialp.pddl.text import parse_action
from ialp.planner.gate import SPECIAL as SPECIAL_ACTIONS
from ialp.planner.gate import FeasibilityGate
from ialp.planner.grammar import action_grammar
from ialp.planner.heuristic import h_add
from ialp.planner.prompts import PlannerPrompt, WorkedExample, feedback_message

__all__ = [
    "NULL_VARIANTS",
    "PRESETS",
    "VARIANTS",
    "ActionSelector",
    "Candidate",
    "Decision",
    "PlannerConfig",
    "PlanningContext",
    "planner_config",
]

log = logging.getLogger(__name__)

VARIANTS = (
    "ialp",
    "no-feasibility",
    "no-optimal-selection",
    "classical",
    "uniform",
    "heuristic",
)
#: Variants that choose without an LLM (baselines every LLM figure is read against).
NULL_VARIANTS = ("classical", "uniform", "heuristic")
ALERT_PENALTY = 3.0  # h_add units: alerting is worse than an action that stands still
DEAD_END_GAP = 10.0  # h_add units for a successor from which the goal is relaxed-unreachable
SELECTIONS = ("sample", "exhaustive")
SCORES = ("logprob", "mean-logprob", "saycan")


@dataclass(frozen=True)
class PlannerConfig:
    """How the planner decides. See :data:`PRESETS` for the named combinations.

    * ``variant``: ``ialp`` (the paper's method), ``no-feasibility`` (grounding predicates
      removed from the problem), ``no-optimal-selection`` (first sample instead of argmax),
      ``classical`` (the oracle: an LLM+P-style baseline), and two nulls that use no LLM:
      ``uniform`` (a seeded uniform choice among the actions the gate lets through, ``alert``
      included) and ``heuristic`` (``stop`` when the gate offers it, else the gate-passing
      action with the lowest h_add after it, ties broken uniformly; ``alert`` when the goal
      is relaxed-unreachable);
    * ``selection``: ``sample`` K completions (the paper) or ``exhaustive``: score every action
      the gate lets through with ``Backend.score`` after the cached prefix;
    * ``constrained``: sample under a grammar of well-formed actions over the known objects;
    * ``examples``: number of in-context worked examples (oracle-made, from other tasks);
    * ``score``: ``logprob`` (sum, the paper), ``mean-logprob`` (length-normalised) or
      ``saycan`` (LLM probability × feasibility × goal progress, SayCan's product form:
      feasibility is the product of the confidences of the true facts the action's
      precondition mentions, 1.0 unless perception reports a confidence; progress is
      ``exp(-progress_weight × (h_add after the action − the best h_add among the
      candidates))``, so the LLM decides among the actions a classical heuristic ranks best).
    """

    variant: str = "ialp"
    k: int = 4
    selection: str = "sample"
    constrained: bool = False
    examples: int = 0
    score: str = "logprob"
    stop_needs_goal: bool = True
    reject_noop: bool = True
    max_rounds: int = 3
    temperature: float = 1.0
    max_tokens: int = 24
    style: str = "compact"
    seed: int = 0
    progress_weight: float = 3.0

    def __post_init__(self) -> None:
        if self.variant not in VARIANTS:
            raise UnknownNameError("planner variant", self.variant, VARIANTS)
        if self.selection not in SELECTIONS:
            raise UnknownNameError("selection", self.selection, SELECTIONS)
        if self.score not in SCORES:
            raise UnknownNameError("score", self.score, SCORES)
        if self.style not in ("compact", "paper"):
            raise UnknownNameError("prompt style", self.style, ("compact", "paper"))
        if self.k < 1 or self.max_rounds < 1 or self.max_tokens < 4:
            raise ConfigError("k and max_rounds must be >= 1 and max_tokens >= 4")
        if self.examples < 0:
            raise ConfigError("examples must be >= 0")

    def label(self) -> str:
        """A short label for tables: the variant and every option that differs from the paper."""
        parts = [self.variant]
        if self.variant == "classical":
            return "classical (oracle)"
        if self.variant == "uniform":
            return "uniform (random gate-passing action)"
        if self.variant == "heuristic":
            return "heuristic (h_add, no LLM)"
        if self.selection == "exhaustive":
            parts.append("exhaustive")
        elif self.k != 4:
            parts.append(f"K={self.k}")
        if self.constrained:
            parts.append("constrained")
        if self.examples:
            parts.append(f"{self.examples} examples")
        if self.score == "saycan":
            parts.append("saycan-product")
        elif self.score == "mean-logprob":
            parts.append("length-normalised")
        return " + ".join(parts)


#: Named planner configurations. ``paper`` is the method as published. ``default`` is the best
#: configuration measured against the null baselines with the embedded models (README,
#: "Figures"): none in which a 135M/270M model chooses the action beats the h_add heuristic, so
#: by default the heuristic chooses and the LLM supplies the goal and the relations. ``llm`` is
#: the best measured configuration in which the LLM chooses (exhaustive scoring of the
#: gate-passing actions, two worked examples, the SayCan-style product with goal progress).
PRESETS: dict[str, PlannerConfig] = {
    "paper": PlannerConfig(),
    "default": PlannerConfig(variant="heuristic"),
    "llm": PlannerConfig(selection="exhaustive", examples=2, score="saycan"),
}


def planner_config(preset: str = "default", **overrides: Any) -> PlannerConfig:
    if preset not in PRESETS:
        raise UnknownNameError("planner preset", preset, PRESETS)
    try:
        return replace(PRESETS[preset], **overrides)
    except TypeError as e:
        raise ConfigError(f"unknown planner option: {e}") from None


@dataclass(frozen=True)
class Candidate:
    """One candidate next action, as generated or scored, and what the gate said about it."""

    text: str
    action: GroundAction | None
    logprob: float
    n_tokens: int
    origin: str  # "sample" | "score" | "oracle" | "null"
    round: int
    verdict: str  # ok | unparseable | infeasible | stop-before-goal | no-op | not-asked
    reason: str = ""
    score: float = -math.inf
    components: dict[str, float] = field(default_factory=dict)
    tokens: tuple[tuple[str, float], ...] = ()

    @property
    def passed(self) -> bool:
        return self.verdict == "ok"

    @property
    def prob(self) -> float:
        return math.exp(self.logprob) if self.logprob > -700 else 0.0

    def to_dict(self) -> dict[str, Any]:
        return {
            "text": self.text,
            "action": None if self.action is None else str(self.action),
            "logprob": self.logprob,
            "prob": self.prob,
            "n_tokens": self.n_tokens,
            "origin": self.origin,
            "round": self.round,
            "verdict": self.verdict,
            "reason": self.reason,
            "score": None if math.isinf(self.score) else self.score,
            "components": dict(self.components),
            "tokens": [list(t) for t in self.tokens],
        }


@dataclass(frozen=True)
class Decision:
    """The chosen action with everything that led to it."""

    action: GroundAction
    reason: str
    candidates: tuple[Candidate, ...]
    rounds: int
    problem: str
    llm_calls: int = 0
    prompt_tokens: int = 0
    cached_tokens: int = 0
    completion_tokens: int = 0
    seconds: float = 0.0
    config: str = ""
    facts: tuple[Any, ...] = ()  # ialp.augment.Fact values the problem was built from
    augment: dict[str, Any] = field(default_factory=dict)  # what augmentation did this step

    @property
    def alert(self) -> bool:
        return self.action.name == "alert"

    def to_dict(self) -> dict[str, Any]:
        return {
            "action": str(self.action),
            "reason": self.reason,
            "rounds": self.rounds,
            "config": self.config,
            "llm_calls": self.llm_calls,
            "prompt_tokens": self.prompt_tokens,
            "cached_tokens": self.cached_tokens,
            "completion_tokens": self.completion_tokens,
            "seconds": self.seconds,
            "problem": self.problem,
            "candidates": [c.to_dict() for c in self.candidates],
        }


_PAREN = re.compile(r"\([^()]*\)")


def read_action(
    text: str, domain: Domain, objects: Sequence[TypedObject]
) -> tuple[GroundAction | None, str]:
    """Parse an LLM answer; when prose surrounds it, the first ``(...)`` group is tried."""
    try:
        return parse_action(text, domain, objects), ""
    except IalpError as first:
        m = _PAREN.search(text)
        if m and m.group(0).strip() != text.strip():
            try:
                return parse_action(m.group(0), domain, objects), ""
            except IalpError as e:
                return None, str(e)
        return None, str(first)


class _Usage:
    def __init__(self) -> None:
        self.calls = 0
        self.prompt = 0
        self.cached = 0
        self.completion = 0

    def add_completions(self, comps: Sequence[Completion]) -> None:
        self.calls += 1
        if comps:
            # one call: the prompt is shared; count it once
            self.prompt += comps[0].prompt_tokens
            self.cached += min(c.cached_tokens for c in comps)
        self.completion += sum(c.completion_tokens for c in comps)

    def add_scores(self, scored: Sequence[Any]) -> None:
        self.calls += 1
        if scored:
            self.prompt += scored[0].prefix_tokens
            self.cached += scored[0].cached_tokens
        self.completion += sum(s.n_tokens for s in scored)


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

    # --- the decision ---
    def decide(self, ctx: PlanningContext) -> Decision:
        t0 = time.perf_counter()
        cfg = self.config
        self._calls += 1
        if cfg.variant == "classical":
            return self._classical(ctx, t0)
        if cfg.variant in ("uniform", "heuristic"):
            return self._null(ctx, t0)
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
        usage = _Usage()
        if cfg.selection == "exhaustive":
            cands = self._exhaustive(ctx, gate, chat, usage)
            return self._select(ctx, cands, 1, problem, usage, t0, gate)
        all_cands: list[Candidate] = []
        for rnd in range(cfg.max_rounds):
            cands = self._sample(ctx, gate, chat, rnd, usage)
            all_cands.extend(cands)
            if any(c.passed for c in cands):
                return self._select(ctx, all_cands, rnd + 1, problem, usage, t0, gate)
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
            usage,
            t0,
        )

    # --- candidate generation ---
    def _sample(
        self,
        ctx: PlanningContext,
        gate: FeasibilityGate,
        chat: tuple[Message, ...],
        rnd: int,
        usage: _Usage,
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
        usage.add_completions(comps)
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
        usage: _Usage,
    ) -> list[Candidate]:
        if gate.check_preconditions:
            options = gate.passing(ctx.state, ctx.goal, ctx.blocked, ctx.revisits)
        else:  # nothing to check: every well-formed action is an option
            options = [*gate.semantics.ground_actions]
        texts = [str(a) for a in options]
        scored = self.backend.score(chat, texts)  # type: ignore[union-attr]
        usage.add_scores(scored)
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
        usage: _Usage,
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
                problem, usage, t0,
            )  # fmt: skip
        if cfg.variant == "no-optimal-selection":
            best = passed[0]
            why = "first candidate that passed the gate (no optimal selection)"
        else:
            best = max(passed, key=lambda c: c.score)
            why = f"highest {cfg.score} among {len(passed)} candidate(s) that passed the gate"
        action = best.action or GroundAction("alert")  # a passed candidate is always parsed
        return self._finish(action, why, scored, rounds, problem, usage, t0)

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

    # --- baselines and bookkeeping ---
    def _null(self, ctx: PlanningContext, t0: float) -> Decision:
        """The ``uniform`` and ``heuristic`` baselines: the same gate, no LLM."""
        cfg = self.config
        problem = ctx.problem_text()
        sem = semantics_for(ctx.domain, tuple(sorted(set(ctx.objects))))
        gate = FeasibilityGate(sem, True, cfg.stop_needs_goal, cfg.reject_noop)
        options = gate.passing(ctx.state, ctx.goal, ctx.blocked, ctx.revisits)
        # seeded by the decision's own input, so a resumed benchmark makes the same choice
        digest = hashlib.blake2b(
            f"{cfg.seed}|{ctx.last}|{problem}".encode(), digest_size=8
        ).digest()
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
        return self._finish(action, why, cands, 1, problem, _Usage(), t0)

    def _classical(self, ctx: PlanningContext, t0: float) -> Decision:
        oracle = Oracle(ctx.domain, ctx.objects)
        problem = ctx.problem_text()
        plan = oracle.plan(ctx.state, ctx.goal)
        if plan is None:
            action, why = GroundAction("alert"), "classical planner: the goal is unreachable"
        elif not plan.actions:
            action, why = GroundAction("stop"), "classical planner: the goal holds"
        else:
            action, why = plan.actions[0], f"first action of an optimal {len(plan)}-step plan"
        cand = Candidate(str(action), action, 0.0, 0, "oracle", 0, "ok", why, score=0.0)
        return self._finish(action, why, [cand], 1, problem, _Usage(), t0)

    def _finish(
        self,
        action: GroundAction,
        reason: str,
        cands: Sequence[Candidate],
        rounds: int,
        problem: str,
        usage: _Usage,
        t0: float,
    ) -> Decision:
        return Decision(
            action=action,
            reason=reason,
            candidates=tuple(cands),
            rounds=rounds,
            problem=problem,
            llm_calls=usage.calls,
            prompt_tokens=usage.prompt,
            cached_tokens=usage.cached,
            completion_tokens=usage.completion,
            seconds=time.perf_counter() - t0,
            config=self.config.label(),
        )


def _dedupe(items: list[tuple[str, str]]) -> list[tuple[str, str]]:
    seen = set()
    out = []
    for it in items:
        if it not in seen:
            seen.add(it)
            out.append(it)
    return out
