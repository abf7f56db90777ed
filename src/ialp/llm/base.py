"""The backend protocol and the pieces every backend shares.

A backend turns a prompt into completions with token log-probabilities, and scores given
continuations of a prefix. The contract, for every backend:

* ``generate(prompt, n=...)`` returns exactly ``n`` completions (``min(n, len(choices))`` in
  choices mode), each with its text, tokens, summed log-probability, finish reason, token
  counts and latency;
* with ``grammar=`` (GBNF) every completion's text is a string of the grammar (backends that
  cannot constrain raise :class:`~ialp.errors.BackendError`);
* with ``choices=`` the backend scores every choice with :meth:`Backend.score` and returns the
  ``n`` best, ranked by summed log-probability (highest first), ``finish_reason="choice"``;
  nothing is sampled, so the ranking is deterministic;
* ``score(prefix, continuations)`` returns one :class:`~ialp.llm.types.Scored` per
  continuation, in the given order. For a chat prefix the chat is rendered with an assistant
  turn opened and the continuation is the assistant's reply from its first character; the
  end-of-turn token is included only with ``include_end=True``;
* sampling is seeded: the same prompt, arguments and ``seed`` give the same completions.
"""

from __future__ import annotations

import contextlib
import math
import threading
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

from ialp.errors import BackendError, ConfigError
from ialp.llm.types import BackendStats, Completion, Prompt, Scored, as_chat, is_chat

__all__ = [
    "Backend",
    "BackendBase",
    "GenerateArgs",
    "StatsCounter",
    "check_continuations",
    "check_prompt",
    "choices_to_completions",
    "derive_seed",
]


@runtime_checkable
class Backend(Protocol):
    """What the planner needs from an LLM."""

    name: str
    model: str

    def generate(
        self,
        prompt: Prompt,
        *,
        n: int = 1,
        max_tokens: int = 48,
        temperature: float = 1.0,
        top_p: float = 1.0,
        stop: Sequence[str] = (),
        grammar: str | None = None,
        choices: Sequence[str] | None = None,
        seed: int | None = None,
    ) -> list[Completion]: ...

    def score(
        self, prefix: Prompt, continuations: Sequence[str], *, include_end: bool = False
    ) -> list[Scored]: ...

    def stats(self) -> BackendStats: ...

    def close(self) -> None: ...


class BackendBase:
    """What every backend does the same way: ``generate`` checks its arguments once, answers
    ``choices=`` by scoring them, and calls the backend's own sampler; ``score`` checks the
    prefix and continuations once and calls the backend's own scorer.

    A backend implements ``_sample(prompt, args, t0) -> list[Completion]`` (``args`` are the
    checked :class:`GenerateArgs`; ``t0`` the call's start) and ``_score(prefix,
    continuations, include_end) -> list[Scored]``, and may override ``_enter(kind, prompt,
    detail)`` — a context manager around each call, for locking, the open check, counting or
    recording — and ``_extra_latency()``.
    """

    name: str = ""
    model: str = ""

    def generate(
        self,
        prompt: Prompt,
        *,
        n: int = 1,
        max_tokens: int = 48,
        temperature: float = 1.0,
        top_p: float = 1.0,
        stop: Sequence[str] = (),
        grammar: str | None = None,
        choices: Sequence[str] | None = None,
        seed: int | None = None,
    ) -> list[Completion]:
        prompt = check_prompt(prompt)
        args = GenerateArgs.check(
            n=n,
            max_tokens=max_tokens,
            temperature=temperature,
            top_p=top_p,
            stop=stop,
            grammar=grammar,
            choices=choices,
            seed=seed,
        )
        with self._enter("generate", prompt, args):
            t0 = time.perf_counter()
            if args.choices is not None:
                scored = self._score(prompt, args.choices, include_end=False)
                return choices_to_completions(
                    scored,
                    args.n,
                    backend=self.name,
                    model=self.model,
                    latency_s=time.perf_counter() - t0 + self._extra_latency(),
                )
            return self._sample(prompt, args, t0)

    def score(
        self, prefix: Prompt, continuations: Sequence[str], *, include_end: bool = False
    ) -> list[Scored]:
        prefix = check_prompt(prefix)
        conts = check_continuations(continuations)
        with self._enter("score", prefix, conts):
            return self._score(prefix, conts, include_end=include_end)

    # -- what a backend provides -------------------------------------------------------------
    @contextlib.contextmanager
    def _enter(self, kind: str, prompt: Prompt, detail: Any) -> Iterator[None]:
        yield

    def _extra_latency(self) -> float:
        return 0.0

    def _sample(self, prompt: Prompt, args: GenerateArgs, t0: float) -> list[Completion]:
        raise NotImplementedError

    def _score(self, prefix: Prompt, conts: Sequence[str], *, include_end: bool) -> list[Scored]:
        raise NotImplementedError


@dataclass(frozen=True)
class GenerateArgs:
    """The checked arguments of one ``generate`` call."""

    n: int
    max_tokens: int
    temperature: float
    top_p: float
    stop: tuple[str, ...]
    grammar: str | None
    choices: tuple[str, ...] | None
    seed: int | None

    @classmethod
    def check(
        cls,
        *,
        n: int,
        max_tokens: int,
        temperature: float,
        top_p: float,
        stop: Sequence[str],
        grammar: str | None,
        choices: Sequence[str] | None,
        seed: int | None,
    ) -> GenerateArgs:
        if not isinstance(n, int) or n < 1:
            raise ConfigError(f"n must be an integer >= 1, got {n!r}")
        if not isinstance(max_tokens, int) or max_tokens < 1:
            raise ConfigError(f"max_tokens must be an integer >= 1, got {max_tokens!r}")
        if not (isinstance(temperature, int | float) and 0.0 <= temperature <= 10.0):
            raise ConfigError(f"temperature must be a number in [0, 10], got {temperature!r}")
        if not (isinstance(top_p, int | float) and 0.0 < top_p <= 1.0):
            raise ConfigError(f"top_p must be a number in (0, 1], got {top_p!r}")
        if isinstance(stop, str):
            stop = (stop,)
        stops = tuple(stop)
        if any(not isinstance(s, str) or not s for s in stops):
            raise ConfigError(f"stop must be a sequence of non-empty strings, got {stop!r}")
        if grammar is not None and (not isinstance(grammar, str) or not grammar.strip()):
            raise ConfigError("grammar must be a non-empty GBNF string or None")
        checked_choices: tuple[str, ...] | None = None
        if choices is not None:
            if isinstance(choices, str):
                raise ConfigError("choices must be a sequence of strings, not one string")
            checked_choices = check_continuations(choices, what="choices")
            if grammar is not None:
                raise ConfigError("pass either grammar= or choices=, not both")
        if seed is not None and (not isinstance(seed, int) or seed < 0):
            raise ConfigError(f"seed must be an integer >= 0 or None, got {seed!r}")
        return cls(
            n, max_tokens, float(temperature), float(top_p), stops, grammar, checked_choices, seed
        )


def check_prompt(prompt: Prompt) -> Prompt:
    """Check a prompt: a non-empty string, or a chat (see :func:`ialp.llm.types.as_chat`)."""
    if isinstance(prompt, str):
        if not prompt:
            raise ConfigError("the prompt is empty")
        return prompt
    if is_chat(prompt) and isinstance(prompt, Sequence):
        return as_chat(prompt)
    raise ConfigError(
        f"a prompt is a str or a tuple of ialp.llm.Message, got {type(prompt).__name__}"
    )


def check_continuations(
    continuations: Sequence[str], *, what: str = "continuations"
) -> tuple[str, ...]:
    if isinstance(continuations, str):
        raise ConfigError(f"{what} must be a sequence of strings, not one string")
    out = tuple(continuations)
    if not out:
        raise ConfigError(f"{what} is empty: give at least one string")
    for c in out:
        if not isinstance(c, str) or not c:
            raise ConfigError(f"{what} must be non-empty strings, got {c!r}")
    return out


def derive_seed(base: int, *parts: int) -> int:
    """A deterministic 63-bit seed from a base seed and counters (SplitMix64 steps)."""
    x = base & 0xFFFFFFFFFFFFFFFF
    for p in (*parts, 0):
        x = (x + 0x9E3779B97F4A7C15 + (p & 0xFFFFFFFFFFFFFFFF)) & 0xFFFFFFFFFFFFFFFF
        z = x
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & 0xFFFFFFFFFFFFFFFF
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & 0xFFFFFFFFFFFFFFFF
        x = z ^ (z >> 31)
    return x >> 1


def choices_to_completions(
    scored: Sequence[Scored],
    n: int,
    *,
    backend: str,
    model: str,
    latency_s: float,
) -> list[Completion]:
    """Rank scored choices (highest summed log-probability first, ties in given order)."""
    order = sorted(range(len(scored)), key=lambda i: (-scored[i].logprob, i))
    out = []
    for i in order[:n]:
        s = scored[i]
        if math.isnan(s.logprob):
            raise BackendError(f"{backend}:{model} returned no log-probability for {s.text!r}")
        out.append(
            Completion(
                text=s.text,
                tokens=s.tokens,
                logprob=s.logprob,
                finish_reason="choice",
                prompt_tokens=s.prefix_tokens,
                cached_tokens=s.cached_tokens,
                completion_tokens=s.n_tokens,
                latency_s=latency_s,
                backend=backend,
                model=model,
            )
        )
    return out


class StatsCounter:
    """Mutable counters behind :meth:`Backend.stats` (thread-safe)."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._stats = BackendStats()

    def add(
        self,
        *,
        calls: int = 0,
        prompt_tokens: int = 0,
        cached_tokens: int = 0,
        generated_tokens: int = 0,
        scored_tokens: int = 0,
        seconds: float = 0.0,
    ) -> None:
        with self._lock:
            s = self._stats
            self._stats = BackendStats(
                calls=s.calls + calls,
                prompt_tokens=s.prompt_tokens + prompt_tokens,
                cached_tokens=s.cached_tokens + cached_tokens,
                evaluated_tokens=s.evaluated_tokens + prompt_tokens - cached_tokens,
                generated_tokens=s.generated_tokens + generated_tokens,
                scored_tokens=s.scored_tokens + scored_tokens,
                seconds=s.seconds + seconds,
            )

    def snapshot(self) -> BackendStats:
        with self._lock:
            return self._stats


class Stopwatch:
    """``with Stopwatch() as sw: ...; sw.seconds``."""

    def __enter__(self) -> Stopwatch:
        self._t0 = time.perf_counter()
        self.seconds = 0.0
        return self

    def __exit__(self, *exc: object) -> None:
        self.seconds = time.perf_counter() - self._t0
