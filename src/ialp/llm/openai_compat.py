"""A backend for OpenAI-compatible HTTP endpoints (OpenAI, vLLM, Ollama, ``llama_cpp.server``).

Chat prompts go to ``/chat/completions`` with ``logprobs=True``; raw text prompts go to the
``/completions`` endpoint with ``logprobs``. What this backend does about known differences:

* **n**: some servers (``llama_cpp.server``) answer ``n=4`` with one choice. The backend counts
  the choices and makes the missing calls itself (with derived seeds, so the extra samples
  differ from each other and stay reproducible), and after the first short answer asks that
  endpoint for one choice per call.
* **log-probabilities**: a choice without token log-probabilities is an error (the IALP score
  needs them) unless ``require_logprobs=False``, in which case ``tokens`` is empty and
  ``logprob`` is NaN. ``llama_cpp.server`` only returns them when started with
  ``--logits_all true``.
* **score()** needs the log-probabilities of *given* text. The chat API cannot do that (it has
  no echo), so only a raw text prefix can be scored: the completions endpoint is called with
  ``echo=True, logprobs=1, max_tokens=1`` on ``prefix + continuation`` and the tokens from the
  continuation's first character on are summed (a token that straddles the boundary counts).
  ``max_tokens=1`` rather than 0 because ``llama_cpp.server`` reads 0 as "no limit". Before
  the first score the backend checks that echoed values belong to their tokens (one greedy
  token, then its echo, on two probe texts): ``llama_cpp.server`` 0.3.x shifts them by one
  position. An endpoint that refuses echo, or fails the check, raises a
  :class:`BackendError` saying it cannot score.
* **chat log-probabilities** are requested with ``top_logprobs >= 1``: ``llama_cpp.server``
  returns none with ``logprobs=True`` alone.
* **grammar**: OpenAI has no GBNF. Servers that take one in the request body name the field
  differently: set ``grammar_field`` (``"grammar"`` for ``llama_cpp.server``,
  ``"guided_grammar"`` for vLLM); without it a grammar request raises.
* **faults**: connection errors, timeouts, HTTP 429 and 5xx are retried with exponential
  backoff (``max_retries``, ``retry_base_s``, ``retry_max_s``), then one
  :class:`BackendError` names the endpoint. Other HTTP errors raise at once.

The API key is read from the environment variable named by ``api_key_env`` when the backend
is made. It is handed to the client and kept nowhere else: not in options, ``repr``, logs,
errors or results. Endpoints other than api.openai.com may run without one.
"""

from __future__ import annotations

import base64
import contextlib
import logging
import math
import os
import time
from collections.abc import Callable, Iterator, Sequence
from typing import Any
from urllib.parse import urlparse

from ialp.errors import BackendError, BackendUnavailable, ConfigError
from ialp.llm.base import (
    BackendBase,
    GenerateArgs,
    StatsCounter,
    derive_seed,
)
from ialp.llm.options import OpenAIOptions
from ialp.llm.retry import Retryable, call_with_retries
from ialp.llm.types import BackendStats, Completion, Message, Prompt, Scored, TokenLogprob

__all__ = ["OpenAIBackend", "OpenAIOptions"]

log = logging.getLogger(__name__)


def _message_payload(m: Message) -> dict[str, Any]:
    if m.image is None:
        return {"role": m.role, "content": m.content}
    url = "data:image/png;base64," + base64.b64encode(bytes(m.image)).decode("ascii")
    return {
        "role": m.role,
        "content": [
            {"type": "text", "text": m.content},
            {"type": "image_url", "image_url": {"url": url}},
        ],
    }


class OpenAIBackend(BackendBase):
    """Talks to an OpenAI-compatible endpoint with the ``openai`` client (see module doc)."""

    name = "openai"

    def __init__(self, options: OpenAIOptions | None = None, **kwargs: Any) -> None:
        if options is None:
            options = OpenAIOptions(**kwargs)
        elif kwargs:
            raise ConfigError("pass either options= or keyword options, not both")
        self.options = options
        self.model = options.model
        self.endpoint = options.base_url.rstrip("/")
        try:
            import openai
        except ImportError:  # pragma: no cover - openai is a core dependency
            raise BackendUnavailable(
                "the openai backend needs the openai client: pip install 'openai>=1.40'"
            ) from None
        self._openai = openai
        key = os.environ.get(options.api_key_env, "")
        if not key:
            if urlparse(self.endpoint).netloc.endswith("api.openai.com"):
                raise BackendUnavailable(
                    f"no API key for {self.endpoint}: set the environment variable "
                    f"{options.api_key_env}"
                )
            key = "no-key"  # local servers ignore it, the client needs a value
        self._client = openai.OpenAI(
            api_key=key, base_url=self.endpoint, timeout=options.timeout_s, max_retries=0
        )
        del key
        self._stats = StatsCounter()
        self._calls = 0
        self._honours_n = True
        self._echo_ok: bool | None = None

    def __repr__(self) -> str:
        return f"OpenAIBackend(model={self.model!r}, base_url={self.endpoint!r})"

    # -- transport ---------------------------------------------------------------------------

    def _request(self, fn: Callable[[], Any]) -> Any:
        openai = self._openai

        def once() -> Any:
            try:
                return fn()
            except openai.APITimeoutError:
                raise Retryable(f"no answer within {self.options.timeout_s:g} s") from None
            except openai.APIConnectionError as e:
                cause = e.__cause__ or e
                raise Retryable(f"connection failed ({type(cause).__name__}: {cause})") from None
            except openai.APIStatusError as e:
                status = e.status_code
                if status == 429 or status >= 500:
                    raise Retryable(
                        f"HTTP {status} {_short(e)}", retry_after=_retry_after(e)
                    ) from None
                raise BackendError(
                    f"LLM endpoint {self.endpoint} refused the request for model "
                    f"{self.model!r}: HTTP {status} {_short(e)}"
                ) from None

        return call_with_retries(once, policy=self.options.retry, endpoint=self.endpoint)

    # -- generation --------------------------------------------------------------------------

    @contextlib.contextmanager
    def _enter(self, kind: str, prompt: Prompt, detail: Any) -> Iterator[None]:
        if kind == "generate":
            self._calls += 1
        yield

    def _sample(self, prompt: Prompt, args: GenerateArgs, t0: float) -> list[Completion]:
        extra: dict[str, Any] = {}
        if args.grammar is not None:
            if not self.options.grammar_field:
                raise BackendError(
                    f"{self.endpoint} ({self.model}): cannot constrain to a grammar: set the "
                    "option grammar_field to the request field your server reads (llama_cpp."
                    "server: 'grammar', vLLM: 'guided_grammar'); OpenAI has none"
                )
            extra[self.options.grammar_field] = args.grammar
        base_seed = (
            args.seed if args.seed is not None else derive_seed(self.options.seed, self._calls)
        )
        out: list[Completion] = []
        request = 0
        while len(out) < args.n:
            want = args.n - len(out) if self._honours_n else 1
            call_seed = base_seed if request == 0 else derive_seed(base_seed, request)
            got = self._generate_once(prompt, args, want, call_seed, extra)
            request += 1
            if len(got) < want:
                if not got:
                    raise BackendError(
                        f"LLM endpoint {self.endpoint} returned no choice for model {self.model!r}"
                    )
                if self._honours_n:
                    log.info(
                        "%s answered n=%d with %d choice(s); making the other calls one by one",
                        self.endpoint,
                        want,
                        len(got),
                    )
                self._honours_n = False
            out.extend(got[:want])
        self._stats.add(calls=1, seconds=time.perf_counter() - t0)
        return out

    def _generate_once(
        self,
        prompt: Prompt,
        args: GenerateArgs,
        n: int,
        seed: int,
        extra: dict[str, Any],
    ) -> list[Completion]:
        common: dict[str, Any] = {
            "model": self.model,
            "n": n,
            "max_tokens": args.max_tokens,
            "temperature": args.temperature,
            "top_p": args.top_p,
            "seed": seed,
        }
        if args.stop:
            common["stop"] = list(args.stop)
        if extra:
            common["extra_body"] = extra
        t0 = time.perf_counter()
        if isinstance(prompt, str):
            response = self._request(
                lambda: self._client.completions.create(
                    prompt=prompt, logprobs=max(1, self.options.top_logprobs), **common
                )
            )
        else:
            # llama_cpp.server returns chat log-probabilities only when top_logprobs is given
            kwargs = dict(common, logprobs=True, top_logprobs=max(1, self.options.top_logprobs))
            messages = [_message_payload(m) for m in prompt]
            response = self._request(
                lambda: self._client.chat.completions.create(messages=messages, **kwargs)
            )
        latency = time.perf_counter() - t0
        usage = getattr(response, "usage", None)
        prompt_tokens = int(getattr(usage, "prompt_tokens", 0) or 0)
        details = getattr(usage, "prompt_tokens_details", None)
        cached = int(getattr(details, "cached_tokens", 0) or 0)
        usage_completion = int(getattr(usage, "completion_tokens", 0) or 0)
        out = []
        for choice in sorted(response.choices or [], key=lambda c: c.index):
            if isinstance(prompt, str):
                text, tokens = choice.text or "", self._completion_tokens(choice)
            else:
                text = (choice.message.content if choice.message else None) or ""
                tokens = self._chat_tokens(choice)
            out.append(self._completion(choice, text, tokens, prompt_tokens, cached, latency))
        if len(out) == 1 and not out[0].tokens and usage_completion:
            out[0] = _with_completion_tokens(out[0], usage_completion)
        self._stats.add(
            prompt_tokens=prompt_tokens,
            cached_tokens=cached,
            generated_tokens=usage_completion or sum(c.completion_tokens for c in out),
        )
        return out

    def _missing_logprobs(self) -> BackendError:
        return BackendError(
            f"LLM endpoint {self.endpoint} returned no token log-probabilities for model "
            f"{self.model!r}; IALP ranks candidates by them (llama_cpp.server: start it with "
            "--logits_all true; or set require_logprobs=false to accept answers without them)"
        )

    def _chat_tokens(self, choice: Any) -> tuple[TokenLogprob, ...] | None:
        content = getattr(getattr(choice, "logprobs", None), "content", None)
        if content is None:
            return None
        return tuple(TokenLogprob(t.token, float(t.logprob)) for t in content)

    def _completion_tokens(self, choice: Any) -> tuple[TokenLogprob, ...] | None:
        lp = getattr(choice, "logprobs", None)
        if lp is None or lp.tokens is None or lp.token_logprobs is None:
            return None
        return tuple(
            TokenLogprob(t, float(v) if v is not None else math.nan)
            for t, v in zip(lp.tokens, lp.token_logprobs, strict=False)
        )

    def _completion(
        self,
        choice: Any,
        text: str,
        tokens: tuple[TokenLogprob, ...] | None,
        prompt_tokens: int,
        cached: int,
        latency: float,
    ) -> Completion:
        reason = choice.finish_reason
        if reason == "content_filter":
            raise BackendError(
                f"LLM endpoint {self.endpoint} withheld the answer (content filter) for model "
                f"{self.model!r}"
            )
        finish = "length" if reason == "length" else "stop"
        if tokens is None:
            if self.options.require_logprobs:
                raise self._missing_logprobs()
            tokens_t: tuple[TokenLogprob, ...] = ()
            total = math.nan
        else:
            tokens_t = tokens
            total = sum(t.logprob for t in tokens_t)
        return Completion(
            text=text,
            tokens=tokens_t,
            logprob=total,
            finish_reason=finish,
            prompt_tokens=prompt_tokens,
            cached_tokens=cached,
            completion_tokens=len(tokens_t),
            latency_s=latency,
            backend=self.name,
            model=self.model,
        )

    # -- scoring -----------------------------------------------------------------------------

    def _score(self, prefix: Prompt, conts: Sequence[str], *, include_end: bool) -> list[Scored]:
        if not isinstance(prefix, str):
            raise BackendError(
                f"{self.endpoint} ({self.model}) cannot score a chat prefix: the chat API "
                "returns log-probabilities only of text it samples, never of given text; use a "
                "raw text prefix (scored with the completions endpoint and echo) or "
                "generate(n=...) candidates instead"
            )
        if include_end:
            raise BackendError(
                f"{self.endpoint} ({self.model}): include_end is not available on an "
                "OpenAI-compatible endpoint (its end-of-text token cannot be sent as text)"
            )
        t0 = time.perf_counter()
        self._check_echo()
        out = [self._score_one(prefix, c) for c in conts]
        self._stats.add(
            calls=1,
            prompt_tokens=sum(s.prefix_tokens for s in out),
            cached_tokens=sum(s.cached_tokens for s in out),
            scored_tokens=sum(s.n_tokens for s in out),
            seconds=time.perf_counter() - t0,
        )
        return out

    def _check_echo(self) -> None:
        """Make sure the endpoint's echo log-probabilities are aligned with their tokens.

        Some servers (llama_cpp.server 0.3.x) report for each echoed token the probability
        distribution of the *next* position. The check: sample one token greedily after a
        probe text, then echo probe + token; the echoed value of that token must be the
        sampled one (up to numerical noise, far below the shift's error).
        """
        if self._echo_ok is not None:
            if not self._echo_ok:
                raise self._echo_error()
            return
        for probe in ("The robot moves to the", "Plan:\n1. open the door\n2."):
            try:
                got = self._request(
                    lambda probe=probe: self._client.completions.create(
                        model=self.model, prompt=probe, max_tokens=1, temperature=0.0, logprobs=1
                    )
                )
            except BackendError as e:
                raise BackendError(
                    f"{self.endpoint} ({self.model}) cannot score: its completions endpoint "
                    f"failed ({e})"
                ) from None
            tokens = self._completion_tokens(got.choices[0]) if got.choices else None
            if not tokens:
                raise BackendError(
                    f"{self.endpoint} ({self.model}) cannot score: the completions endpoint "
                    "returns no log-probabilities"
                )
            text, value = tokens[0].token, tokens[0].logprob
            echoed = self._score_one(probe, text)
            if not echoed.tokens or abs(echoed.logprob - value) >= 1.0:
                self._echo_ok = False
                raise self._echo_error()
        self._echo_ok = True

    def _echo_error(self) -> BackendError:
        return BackendError(
            f"{self.endpoint} ({self.model}) cannot score: its echo log-probabilities do not "
            "belong to the tokens they are reported for (llama_cpp.server reports each "
            "token with the next position's distribution); rank generated candidates "
            "instead, or use the embedded llama-cpp backend to score"
        )

    def _score_one(self, prefix: str, continuation: str) -> Scored:
        full = prefix + continuation
        t0 = time.perf_counter()
        try:
            response = self._request(
                lambda: self._client.completions.create(
                    model=self.model,
                    prompt=full,
                    echo=True,
                    logprobs=1,
                    max_tokens=1,
                    temperature=0.0,
                )
            )
        except BackendError as e:
            raise BackendError(
                f"{self.endpoint} ({self.model}) cannot score: the completions endpoint with "
                f"echo=True and logprobs was refused ({e})"
            ) from None
        latency = time.perf_counter() - t0
        choice = response.choices[0] if response.choices else None
        lp = getattr(choice, "logprobs", None)
        if (
            lp is None
            or not lp.tokens
            or lp.token_logprobs is None
            or lp.text_offset is None
            or not (choice.text or "").startswith(full)
        ):
            raise BackendError(
                f"{self.endpoint} ({self.model}) cannot score: its echo answer carries no "
                "token log-probabilities of the prompt (llama_cpp.server: --logits_all true)"
            )
        start, end = len(prefix), len(full)
        tokens = []
        n_prefix = 0
        for tok, value, offset in zip(lp.tokens, lp.token_logprobs, lp.text_offset, strict=False):
            if offset >= end:
                break  # the generated token
            if offset + len(tok) <= start:
                n_prefix += 1
                continue
            if value is None:
                raise BackendError(
                    f"{self.endpoint} ({self.model}) gave no log-probability for token {tok!r}"
                )
            tokens.append(TokenLogprob(tok, float(value)))
        usage = getattr(response, "usage", None)
        details = getattr(usage, "prompt_tokens_details", None)
        return Scored(
            text=continuation,
            logprob=sum(t.logprob for t in tokens),
            tokens=tuple(tokens),
            prefix_tokens=n_prefix,
            cached_tokens=int(getattr(details, "cached_tokens", 0) or 0),
            latency_s=latency,
        )

    def stats(self) -> BackendStats:
        return self._stats.snapshot()

    def close(self) -> None:
        self._client.close()


def _with_completion_tokens(c: Completion, n: int) -> Completion:
    data = c.to_dict()
    data["completion_tokens"] = n
    return Completion.from_dict(data)


def _short(e: Exception) -> str:
    body = getattr(e, "body", None)
    message = None
    if isinstance(body, dict):
        err = body.get("error", body)
        message = err.get("message") if isinstance(err, dict) else str(err)
    text = str(message or getattr(e, "message", "") or e)
    return text if len(text) <= 200 else text[:197] + "..."


def _retry_after(e: Exception) -> float | None:
    response = getattr(e, "response", None)
    headers = getattr(response, "headers", None)
    if not headers:
        return None
    value = headers.get("retry-after")
    try:
        return float(value) if value is not None else None
    except ValueError:
        return None
