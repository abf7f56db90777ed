"""What ``ialp bench grounding`` counts: a confusion count per predicate and a report per
recognition condition (shared by the map and the manipulation protocols)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

__all__ = ["Counts", "GroundingReport"]


@dataclass
class Counts:
    tp: int = 0
    fp: int = 0
    fn: int = 0
    tn: int = 0

    def add(self, predicted: bool, truth: bool) -> None:
        if predicted and truth:
            self.tp += 1
        elif predicted:
            self.fp += 1
        elif truth:
            self.fn += 1
        else:
            self.tn += 1

    @property
    def precision(self) -> float:
        return self.tp / (self.tp + self.fp) if self.tp + self.fp else 1.0

    @property
    def recall(self) -> float:
        return self.tp / (self.tp + self.fn) if self.tp + self.fn else 1.0

    @property
    def n(self) -> int:
        return self.tp + self.fp + self.fn + self.tn


@dataclass
class GroundingReport:
    condition: str
    counts: dict[str, Counts] = field(default_factory=dict)
    step_seconds: list[float] = field(default_factory=list)
    errors: list[dict[str, Any]] = field(default_factory=list)
    extra: dict[str, Any] = field(default_factory=dict)

    def rows(self) -> list[dict[str, Any]]:
        return [
            {
                "condition": self.condition,
                "predicate": p,
                "n": c.n,
                "positives": c.tp + c.fn,
                "precision": c.precision,
                "recall": c.recall,
                "tp": c.tp,
                "fp": c.fp,
                "fn": c.fn,
            }
            for p, c in self.counts.items()
        ]
