"""``ScriptedBackend``: a TEST DOUBLE that replays scripted replies.

It stands in for a real LLM in unit tests of the code above this layer (planner, prompts,
traces). It never runs a model: it returns the replies it was given, in order, with
deterministic made-up token log-probabilities, and it records every call so a test can check
what was asked. It is registered as ``scripted`` and is never the default of anything.

What it does and does not honour:

* ``replies``: each entry serves one ``generate`` call; an entry is one text or a list of
  texts. A call with ``n`` larger than the entry's list reuses its texts cyclically. A
  callable ``replies(prompt, n)`` returning a list of texts is used instead of a queue.
* token log-probabilities: the text is split into word/punctuation tokens; each token's
  log-probability is a fixed function of its text (a hash mapped into [-2.5, -0.05]), unless
  ``logprobs`` maps the whole text to a total, which is then spread evenly over its tokens.
  ``score()`` uses the same function, so generated and scored values agree exactly.
* ``max_tokens`` cuts a reply (``finish_reason="length"``) and ``stop`` strings end it.
* ``choices`` are ranked by the same scores; ``grammar`` is recorded, **not enforced**.
"""

from __future__ import annotations

import contextlib
import hashlib
import re
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from ialp.errors import BackendError, ConfigError
from ialp.llm.base import BackendBase, GenerateArgs, StatsCounter
from ialp.llm.types import BackendStats, Completion, Prompt, Scored, TokenLogprob

__all__ = ["ScriptedBackend", "ScriptedCall", "scripted_tokens"]

_TOKEN = re.compile(r"\s*(?:\w+|[^\w\s])|\s+$")

Replies = Sequence[str | Sequence[str]] | Callable[[Prompt, int], Sequence[str]]


def scripted_tokens(text: str) -> list[str]:
    """Split ``text`` the way the double does: ``"".join(scripted_tokens(t)) == t``."""
    return _TOKEN.findall(text)


def _token_logprob(token: str) -> float:
    digest = hashlib.blake2b(token.encode("utf-8"), digest_size=4).digest()
    u = int.from_bytes(digest, "little") / 2**32
    return -0.05 - 2.45 * u


@dataclass(frozen=True)
class ScriptedCall:
    """One recorded call: ``method`` is ``"generate"`` or ``"score"``."""

    method: str
    prompt: Prompt
    kwargs: dict[str, Any] = field(default_factory=dict)


class ScriptedBackend(BackendBase):
    """Test double: replays ``replies`` with deterministic log-probabilities (see module doc)."""

    name = "scripted"

    def __init__(
        self,
        replies: Replies = (),
        *,
        logprobs: Mapping[str, float] | None = None,
        model: str = "script",
        latency_s: float = 0.0,
    ) -> None:
        if isinstance(replies, str):
            raise ConfigError("replies must be a list of replies (or a callable), not one string")
        self.model = model
        self._rule: Callable[[Prompt, int], Sequence[str]] | None = None
        self._queue: list[tuple[str, ...]] = []
        if callable(replies):
            self._rule = replies
        else:
            for entry in replies:
                texts = (entry,) if isinstance(entry, str) else tuple(entry)
                if not texts or any(not isinstance(t, str) for t in texts):
                    raise ConfigError(f"a scripted reply is a str or a list of str, got {entry!r}")
                self._queue.append(texts)
        self._logprobs = dict(logprobs or {})
        self._latency_s = float(latency_s)
        self._stats = StatsCounter()
        self.calls: list[ScriptedCall] = []
        self.closed = False

    def __repr__(self) -> str:
        return f"ScriptedBackend(model={self.model!r}, replies_left={len(self._queue)})"

    @property
    def replies_left(self) -> int:
        return len(self._queue)

    def _tokens(self, text: str) -> tuple[TokenLogprob, ...]:
        pieces = scripted_tokens(text)
        if text in self._logprobs and pieces:
            each = self._logprobs[text] / len(pieces)
            return tuple(TokenLogprob(p, each) for p in pieces)
        return tuple(TokenLogprob(p, _token_logprob(p)) for p in pieces)

    def _prompt_len(self, prompt: Prompt) -> int:
        text = prompt if isinstance(prompt, str) else "\n".join(m.content for m in prompt)
        return len(scripted_tokens(text))

    def _check_open(self) -> None:
        if self.closed:
            raise BackendError("the scripted backend was closed")

    @contextlib.contextmanager
    def _enter(self, kind: str, prompt: Prompt, detail: Any) -> Iterator[None]:
        self._check_open()
        if kind == "generate":
            args = detail
            kwargs = {
                "n": args.n,
                "max_tokens": args.max_tokens,
                "temperature": args.temperature,
                "top_p": args.top_p,
                "stop": args.stop,
                "grammar": args.grammar,
                "choices": args.choices,
                "seed": args.seed,
            }
            self.calls.append(ScriptedCall("generate", prompt, kwargs))
        else:
            self.calls.append(ScriptedCall("score", prompt, {"continuations": detail}))
        yield

    def _extra_latency(self) -> float:
        return self._latency_s

    def _sample(self, prompt: Prompt, args: GenerateArgs, t0: float) -> list[Completion]:
        texts = self._next_texts(prompt, args.n)
        prompt_len = self._prompt_len(prompt)
        out = []
        for text in texts:
            finish = "stop"
            for s in args.stop:
                cut = text.find(s)
                if cut >= 0:
                    text = text[:cut]
            tokens = self._tokens(text)
            if len(tokens) > args.max_tokens:
                tokens = tokens[: args.max_tokens]
                text = "".join(t.token for t in tokens)
                finish = "length"
            out.append(
                Completion(
                    text=text,
                    tokens=tokens,
                    logprob=sum(t.logprob for t in tokens),
                    finish_reason=finish,
                    prompt_tokens=prompt_len,
                    cached_tokens=0,
                    completion_tokens=len(tokens),
                    latency_s=self._latency_s,
                    backend=self.name,
                    model=self.model,
                )
            )
        self._stats.add(
            calls=1,
            prompt_tokens=prompt_len,
            generated_tokens=sum(c.completion_tokens for c in out),
            seconds=time.perf_counter() - t0,
        )
        return out

    def _next_texts(self, prompt: Prompt, n: int) -> list[str]:
        if self._rule is not None:
            texts = list(self._rule(prompt, n))
            if not texts or any(not isinstance(t, str) for t in texts):
                raise BackendError(f"the scripted rule returned {texts!r}: expected a list of str")
        else:
            if not self._queue:
                raise BackendError(
                    f"the scripted backend has no reply left (it answered "
                    f"{sum(c.method == 'generate' for c in self.calls) - 1} generate calls)"
                )
            texts = list(self._queue.pop(0))
        return [texts[i % len(texts)] for i in range(n)]

    def _score(self, prefix: Prompt, conts: Sequence[str], *, include_end: bool) -> list[Scored]:
        prefix_len = self._prompt_len(prefix)
        out = []
        for c in conts:
            tokens = self._tokens(c)
            if include_end:
                tokens = (*tokens, TokenLogprob("<end>", -0.1))
            out.append(
                Scored(
                    text=c,
                    logprob=sum(t.logprob for t in tokens),
                    tokens=tokens,
                    prefix_tokens=prefix_len,
                    cached_tokens=0,
                    latency_s=self._latency_s,
                )
            )
        self._stats.add(
            calls=1, prompt_tokens=prefix_len, scored_tokens=sum(s.n_tokens for s in out)
        )
        return out

    def stats(self) -> BackendStats:
        return self._stats.snapshot()

    def close(self) -> None:
        self.closed = True
