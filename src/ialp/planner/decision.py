"""What one planning step produced: the candidates weighed and the :class:`Decision`."""

from __future__ import annotations

import math
import re
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from ialp.errors import IalpError
from ialp.llm import Usage
from ialp.pddl.model import Domain, GroundAction, TypedObject
from ialp.pddl.text import parse_action

__all__ = ["Candidate", "Decision", "finish", "read_action"]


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
    usage: Usage = field(default_factory=Usage)  # LLM calls and tokens (augmentation too)
    seconds: float = 0.0
    config: str = ""
    facts: tuple[Any, ...] = ()  # ialp.facts.Fact values the problem was built from
    augment: dict[str, Any] = field(default_factory=dict)  # what augmentation did this step

    @property
    def alert(self) -> bool:
        return self.action.name == "alert"

    @property
    def llm_calls(self) -> int:
        return self.usage.calls

    @property
    def prompt_tokens(self) -> int:
        return self.usage.prompt

    @property
    def cached_tokens(self) -> int:
        return self.usage.cached

    @property
    def completion_tokens(self) -> int:
        return self.usage.completion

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


def finish(
    action: GroundAction,
    reason: str,
    cands: Sequence[Candidate],
    rounds: int,
    problem: str,
    usage: Usage,
    t0: float,
    label: str,
) -> Decision:
    """The decision record, timed from ``t0`` (``time.perf_counter()``)."""
    return Decision(
        action=action,
        reason=reason,
        candidates=tuple(cands),
        rounds=rounds,
        problem=problem,
        usage=usage,
        seconds=time.perf_counter() - t0,
        config=label,
    )
