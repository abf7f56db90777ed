"""Values that cross the LLM layer: prompts, completions, scores, counters.

Everything here is a frozen dataclass so that a planner trace can store it as it is and a
replay can rebuild it with :meth:`Completion.from_dict` / :meth:`Scored.from_dict`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields
from typing import Any, Literal

from ialp.errors import BackendError, ConfigError

__all__ = [
    "FINISH_REASONS",
    "ROLES",
    "BackendStats",
    "Completion",
    "IncompleteCompletion",
    "Message",
    "Prompt",
    "Scored",
    "TokenLogprob",
    "Usage",
    "as_chat",
    "is_chat",
    "require_complete",
]

Role = Literal["system", "user", "assistant"]
ROLES: tuple[str, ...] = ("system", "user", "assistant")

#: ``stop``: the model ended its answer (end-of-turn token or a stop string);
#: ``length``: cut off at ``max_tokens``; ``choice``: picked from a fixed set of choices.
FINISH_REASONS: tuple[str, ...] = ("stop", "length", "choice")


@dataclass(frozen=True)
class Message:
    """One chat turn. ``image`` holds PNG bytes for vision prompts (``None`` otherwise)."""

    role: Role
    content: str
    image: bytes | None = None

    def __post_init__(self) -> None:
        if self.role not in ROLES:
            raise ConfigError(f"unknown message role {self.role!r}; accepted: {', '.join(ROLES)}")
        if not isinstance(self.content, str):
            raise ConfigError(f"message content must be a str, got {type(self.content).__name__}")
        if self.image is not None and not isinstance(self.image, bytes | bytearray):
            raise ConfigError(f"message image must be PNG bytes, got {type(self.image).__name__}")

    def __repr__(self) -> str:  # keep traces readable: never dump image bytes
        image = f", image=<{len(self.image)} bytes>" if self.image is not None else ""
        return f"Message(role={self.role!r}, content={self.content!r}{image})"


#: A raw text prompt, or a chat as a tuple of messages.
Prompt = str | tuple[Message, ...]


def is_chat(prompt: Prompt | Sequence[Message]) -> bool:
    """True for a chat (a sequence of :class:`Message`), False for raw text."""
    return not isinstance(prompt, str)


def as_chat(prompt: Sequence[Message]) -> tuple[Message, ...]:
    """Check a chat prompt and return it as a tuple."""
    chat = tuple(prompt)
    if not chat:
        raise ConfigError("a chat prompt needs at least one message")
    for m in chat:
        if not isinstance(m, Message):
            raise ConfigError(
                f"a chat prompt is a sequence of ialp.llm.Message, got {type(m).__name__}"
            )
    if chat[-1].role == "assistant":
        raise ConfigError(
            "a chat prompt must not end with an assistant message: the backend opens the "
            "assistant turn itself (to score a given answer use score(prefix, [answer]))"
        )
    return chat


@dataclass(frozen=True)
class TokenLogprob:
    """One token of a completion and the model's log-probability of it (natural log)."""

    token: str
    logprob: float


def _tokens_from(value: Any) -> tuple[TokenLogprob, ...]:
    out = []
    for t in value:
        out.append(t if isinstance(t, TokenLogprob) else TokenLogprob(**t))
    return tuple(out)


@dataclass(frozen=True)
class Completion:
    """One answer of a backend.

    ``logprob`` is the sum of ``tokens[i].logprob`` over the answer's tokens (the IALP score).
    The end-of-turn token is not among ``tokens``; when the answer ended with one, its
    log-probability is in ``end_logprob`` (``None`` when the answer ended on a stop string, was
    cut off, or the backend does not report it).

    Cache accounting: ``prompt_tokens`` is the prompt length; ``cached_tokens`` of them were
    reused from the backend's cache and ``prompt_tokens - cached_tokens`` were evaluated.
    ``completion_tokens`` counts what the backend generated, including tokens of a stop string
    that were cut from ``text``. ``latency_s`` is the wall time of the call that produced it.

    ``complete`` and ``issue`` are computed: an answer that is empty or was cut off at
    ``max_tokens`` is not complete, and ``issue`` says why. Use :func:`require_complete` where
    only a complete answer may be used.
    """

    text: str
    tokens: tuple[TokenLogprob, ...]
    logprob: float
    finish_reason: str
    prompt_tokens: int = 0
    cached_tokens: int = 0
    completion_tokens: int = 0
    latency_s: float = 0.0
    end_logprob: float | None = None
    backend: str = ""
    model: str = ""
    complete: bool = field(init=False)
    issue: str | None = field(init=False)

    def __post_init__(self) -> None:
        if self.finish_reason not in FINISH_REASONS:
            raise ConfigError(
                f"unknown finish reason {self.finish_reason!r}; "
                f"accepted: {', '.join(FINISH_REASONS)}"
            )
        if self.finish_reason == "length":
            issue: str | None = f"cut off at the token limit after {self.completion_tokens} tokens"
        elif not self.text.strip():
            issue = "empty answer"
        else:
            issue = None
        object.__setattr__(self, "tokens", tuple(self.tokens))
        object.__setattr__(self, "issue", issue)
        object.__setattr__(self, "complete", issue is None)

    @property
    def mean_logprob(self) -> float:
        """Average token log-probability (``-inf`` for an answer without tokens)."""
        return self.logprob / len(self.tokens) if self.tokens else -math.inf

    @property
    def evaluated_tokens(self) -> int:
        """Prompt tokens this answer had to evaluate (not served from the cache)."""
        return self.prompt_tokens - self.cached_tokens

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict (tokens as ``{"token", "logprob"}``), computed fields included."""
        out: dict[str, Any] = {}
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "tokens":
                value = [{"token": t.token, "logprob": t.logprob} for t in value]
            out[f.name] = value
        return out

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Completion:
        """Rebuild a completion from :meth:`to_dict` output (computed fields are recomputed)."""
        known = {f.name for f in fields(cls) if f.init}
        kwargs = {k: v for k, v in data.items() if k in known}
        kwargs["tokens"] = _tokens_from(kwargs.get("tokens", ()))
        return cls(**kwargs)


class IncompleteCompletion(BackendError):
    """A caller asked for a complete answer and got an empty or cut-off one."""

    def __init__(self, completion: Completion, what: str = "answer"):
        self.completion = completion
        preview = completion.text if len(completion.text) <= 80 else completion.text[:77] + "..."
        source = f" from {completion.backend}:{completion.model}" if completion.backend else ""
        super().__init__(
            f"incomplete {what}{source}: {completion.issue} (text {preview!r}); "
            "raise max_tokens or make the prompt ask for a shorter answer"
        )


def require_complete(completion: Completion, what: str = "answer") -> Completion:
    """Return ``completion`` if it is complete, else raise :class:`IncompleteCompletion`."""
    if not completion.complete:
        raise IncompleteCompletion(completion, what)
    return completion


@dataclass(frozen=True)
class Scored:
    """The log-probability of one given continuation after a prefix.

    ``tokens`` are the continuation's tokens as the model saw them (plus the end-of-turn
    token when scoring with ``include_end=True``); ``logprob`` is their sum.
    ``prefix_tokens``/``cached_tokens`` report the prefix length and how much of it came
    from the cache.
    """

    text: str
    logprob: float
    tokens: tuple[TokenLogprob, ...]
    prefix_tokens: int = 0
    cached_tokens: int = 0
    latency_s: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "tokens", tuple(self.tokens))

    @property
    def n_tokens(self) -> int:
        return len(self.tokens)

    @property
    def mean_logprob(self) -> float:
        """Average token log-probability, for comparing continuations of different lengths."""
        return self.logprob / len(self.tokens) if self.tokens else -math.inf

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "tokens":
                value = [{"token": t.token, "logprob": t.logprob} for t in value]
            out[f.name] = value
        return out

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Scored:
        known = {f.name for f in fields(cls)}
        kwargs = {k: v for k, v in data.items() if k in known}
        kwargs["tokens"] = _tokens_from(kwargs.get("tokens", ()))
        return cls(**kwargs)


@dataclass(frozen=True)
class BackendStats:
    """Counters of one backend since it was made.

    ``prompt_tokens`` = ``evaluated_tokens`` + ``cached_tokens``: prompt tokens the backend
    had to evaluate and those it reused from its cache.
    """

    calls: int = 0
    prompt_tokens: int = 0
    cached_tokens: int = 0
    evaluated_tokens: int = 0
    generated_tokens: int = 0
    scored_tokens: int = 0
    seconds: float = 0.0

    @property
    def cache_hit_rate(self) -> float:
        return self.cached_tokens / self.prompt_tokens if self.prompt_tokens else 0.0


@dataclass(frozen=True)
class Usage:
    """What LLM calls cost: ``calls``, ``prompt`` tokens (of them ``cached`` from the prefix
    cache) and ``completion`` tokens generated or scored. Usages add up with ``+``."""

    calls: int = 0
    prompt: int = 0
    cached: int = 0
    completion: int = 0

    def __add__(self, other: Usage) -> Usage:
        if not isinstance(other, Usage):
            return NotImplemented
        return Usage(
            self.calls + other.calls,
            self.prompt + other.prompt,
            self.cached + other.cached,
            self.completion + other.completion,
        )

    @property
    def evaluated(self) -> int:
        """Prompt tokens the backend had to evaluate (not served from its cache)."""
        return self.prompt - self.cached

    @classmethod
    def of_call(cls, results: Sequence[Completion | Scored]) -> Usage:
        """One backend call's usage from what it returned (the prompt is shared, so it is
        counted once; completions or scored continuations add their own tokens)."""
        if not results:
            return cls(calls=1)
        first = results[0]
        if isinstance(first, Completion):
            comps = [r for r in results if isinstance(r, Completion)]
            return cls(
                1,
                first.prompt_tokens,
                min(c.cached_tokens for c in comps),
                sum(c.completion_tokens for c in comps),
            )
        scored = [r for r in results if isinstance(r, Scored)]
        return cls(1, first.prefix_tokens, first.cached_tokens, sum(len(x.tokens) for x in scored))

    def to_dict(self) -> dict[str, int]:
        return {
            "calls": self.calls,
            "prompt": self.prompt,
            "cached": self.cached,
            "evaluated": self.evaluated,
            "completion": self.completion,
        }
