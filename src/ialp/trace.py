"""Traces: one JSON line per step, written as it happens (flushed), so a crash loses nothing
already done. A trace starts with an ``episode`` header line and ends with a ``result`` line.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from ialp.errors import IalpError

__all__ = ["StepRecord", "TraceWriter", "read_trace"]

SCHEMA = "ialp.trace/1"


@dataclass(frozen=True)
class StepRecord:
    """Everything needed to replay and judge one step."""

    step: int
    observation: Mapping[str, Any]
    facts: tuple[Mapping[str, Any], ...]
    problem: str
    decision: Mapping[str, Any]
    outcome: Mapping[str, Any]
    timings: Mapping[str, float]
    tokens: Mapping[str, int]
    llm_calls: int
    augment: Mapping[str, Any] = field(default_factory=dict)
    #: What the world knows and the robot does not (true refusal reason, injected faults,
    #: flipped percepts): written for judging and debugging, never given to the planner.
    privileged: Mapping[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {
            "kind": "step",
            "step": self.step,
            "observation": dict(self.observation),
            "facts": [dict(f) for f in self.facts],
            "problem": self.problem,
            "augment": dict(self.augment),
            "decision": dict(self.decision),
            "outcome": dict(self.outcome),
            "timings": dict(self.timings),
            "tokens": dict(self.tokens),
            "llm_calls": self.llm_calls,
            "privileged": dict(self.privileged),
        }


def _clean(obj: Any) -> Any:
    """JSON-safe: infinities become None, tuples lists, unknown objects strings."""
    if isinstance(obj, float):
        return None if math.isnan(obj) or math.isinf(obj) else obj
    if isinstance(obj, Mapping):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple | set | frozenset):
        return [_clean(v) for v in obj]
    if obj is None or isinstance(obj, str | int | bool):
        return obj
    return str(obj)


_SECRET_KEYS = ("api_key", "authorization", "token_secret")


def _redact(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {
            k: ("<redacted>" if any(s in k.lower() for s in _SECRET_KEYS) else _redact(v))
            for k, v in obj.items()
        }
    if isinstance(obj, list):
        return [_redact(v) for v in obj]
    return obj


class TraceWriter:
    """Appends JSON lines to ``path``; each line is flushed and fsynced when written."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._fh: IO[str] | None = self.path.open("a", encoding="utf-8")
        except OSError as e:
            raise IalpError(f"cannot write the trace {self.path}: {e.strerror or e}") from None

    def write(self, record: Mapping[str, Any]) -> None:
        if self._fh is None:
            raise IalpError(f"trace {self.path} is closed")
        self._fh.write(json.dumps(_redact(_clean(record)), ensure_ascii=False) + "\n")
        self._fh.flush()
        os.fsync(self._fh.fileno())

    def step(self, record: StepRecord) -> None:
        self.write(record.to_dict())

    def close(self) -> None:
        if self._fh is not None:
            self._fh.close()
            self._fh = None

    def __enter__(self) -> TraceWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def read_trace(path: str | Path) -> Iterator[dict[str, Any]]:
    """The records of a trace, in order (a torn last line from a crash is skipped)."""
    p = Path(path)
    try:
        # split on newlines only: str.splitlines would also cut at U+2028/U+2029, which
        # JSON strings written with ensure_ascii=False may hold (an instruction, a model output)
        lines = p.read_text(encoding="utf-8").split("\n")
    except OSError as e:
        raise IalpError(f"cannot read the trace {p}: {e.strerror or e}") from None
    for i, line in enumerate(lines):
        if not line.strip():
            continue
        try:
            yield json.loads(line)
        except json.JSONDecodeError:
            if i == len(lines) - 1:
                return  # the process died while writing the last line
            raise IalpError(f"{p}:{i + 1}: not a JSON line") from None
