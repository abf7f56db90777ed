"""Bounded retries with exponential backoff for calls to remote endpoints."""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import TypeVar

from ialp.errors import BackendError, ConfigError

__all__ = ["RetryPolicy", "Retryable", "call_with_retries"]

log = logging.getLogger(__name__)

T = TypeVar("T")


@dataclass(frozen=True)
class RetryPolicy:
    """``retries`` more tries after the first; the k-th waits ``min(max_s, base_s * factor**k)``.

    A server's ``Retry-After`` (seconds) replaces the computed wait when it is not longer than
    ``max_s``.
    """

    retries: int = 3
    base_s: float = 0.5
    factor: float = 2.0
    max_s: float = 8.0

    def __post_init__(self) -> None:
        if not isinstance(self.retries, int) or self.retries < 0:
            raise ConfigError(f"retries must be an integer >= 0, got {self.retries!r}")
        if self.base_s < 0 or self.max_s < 0:
            raise ConfigError(
                f"retry delays must be >= 0 seconds, got base {self.base_s!r}, max {self.max_s!r}"
            )
        if self.factor < 1:
            raise ConfigError(f"the backoff factor must be >= 1, got {self.factor!r}")

    def delays(self) -> Iterator[float]:
        for k in range(self.retries):
            yield min(self.max_s, self.base_s * self.factor**k)


class Retryable(Exception):
    """Raised inside a retried call for a transient failure (``retry_after`` in seconds)."""

    def __init__(self, reason: str, retry_after: float | None = None):
        super().__init__(reason)
        self.reason = reason
        self.retry_after = retry_after


def call_with_retries(
    fn: Callable[[], T],
    *,
    policy: RetryPolicy,
    endpoint: str,
    sleep: Callable[[float], None] = time.sleep,
) -> T:
    """Call ``fn`` until it returns; a :class:`Retryable` from it is retried per ``policy``.

    After the last try a :class:`~ialp.errors.BackendError` names the endpoint, the number of
    tries and every failure seen. Any other exception from ``fn`` passes through at once.
    """
    failures: list[str] = []
    delays = policy.delays()
    while True:
        try:
            return fn()
        except Retryable as e:
            failures.append(e.reason)
            wait = next(delays, None)
            if wait is None:
                break
            if e.retry_after is not None and 0 <= e.retry_after <= policy.max_s:
                wait = e.retry_after
            log.warning(
                "%s: %s; retry %d/%d in %.2f s",
                endpoint,
                e.reason,
                len(failures),
                policy.retries,
                wait,
            )
            sleep(wait)
    seen = "; ".join(dict.fromkeys(failures))
    raise BackendError(f"LLM endpoint {endpoint} failed after {len(failures)} tries: {seen}")
