"""Facts: one predicate value with where it came from, why it is believed and how surely.

This is the one type for a predicate value anywhere in ialp: a world's perception reports its
outputs as facts (``Observation.percepts``), the augmentation answers promptable predicates
with facts, and the planning problem is built from them. The trace keeps every one.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from ialp.errors import ConfigError
from ialp.pddl.logic import Atom
from ialp.pddl.model import State

__all__ = ["SOURCES", "Fact", "state_of"]

#: Source labels. ``perception:<mechanism>`` and ``world-sensor:<sensor>`` carry a suffix (the
#: mechanism: ``voxel-map+a*``, ``segmentation``, ``grasp-sampler``, ``gripper``...).
#: ``privileged:<what>`` marks a fact read from a simulator's ground truth (never a robot's).
SOURCES = (
    "llm",
    "vlm",
    "perception",
    "world-sensor",
    "privileged",
    "belief",
    "instruction",
    "random",
    "given",
)


@dataclass(frozen=True)
class Fact:
    """``atom`` is ``value`` according to ``source``, with ``confidence`` in [0, 1].

    ``evidence`` says why (JSON-compatible: a path length, a grasp count, a reachability
    score, the raw answer of a prompt...). ``confidence`` is the source's own certainty (a
    detector's score, a model's probability of its answer); 1.0 where the source gives none.
    The planner's SayCan-style score multiplies the confidences of the preconditions an action
    relies on into its feasibility term (:mod:`ialp.planner.selector`).
    """

    atom: Atom
    value: bool
    source: str
    evidence: Mapping[str, Any] = field(default_factory=dict)
    confidence: float = 1.0

    def __post_init__(self) -> None:
        if not 0.0 <= self.confidence <= 1.0:
            raise ConfigError(
                f"the confidence of {self.atom} must be in [0, 1], got {self.confidence}"
            )
        kind = self.source.split(":", 1)[0]
        if kind not in SOURCES:
            raise ConfigError(
                f"unknown fact source {self.source!r}; accepted: {', '.join(SOURCES)} "
                "(perception, world-sensor and privileged take ':<mechanism>')"
            )

    @property
    def predicate(self) -> str:
        return self.atom.predicate

    @property
    def args(self) -> tuple[str, ...]:
        return self.atom.args

    @property
    def mechanism(self) -> str:
        """What produced it: the part of ``source`` after ``perception:``/``world-sensor:``."""
        return self.source.split(":", 1)[1] if ":" in self.source else self.source

    def key(self) -> tuple[str, tuple[str, ...]]:
        return (self.atom.predicate, self.atom.args)

    def to_dict(self) -> dict[str, Any]:
        return {
            "atom": str(self.atom),
            "value": self.value,
            "source": self.source,
            "confidence": self.confidence,
            "evidence": dict(self.evidence),
        }


def state_of(facts: Iterable[Fact]) -> State:
    """The closed-world state of the true facts (later facts about an atom override earlier)."""
    latest: dict[Atom, bool] = {}
    for f in facts:
        latest[f.atom] = f.value
    return State.of(a for a, v in latest.items() if v)
