"""Facts: one predicate value with where it came from and why it is believed."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from ialp.pddl.logic import Atom
from ialp.pddl.model import State

__all__ = ["SOURCES", "Fact", "state_of"]

#: Source labels. ``perception:<mechanism>`` and ``world-sensor:<sensor>`` carry a suffix.
SOURCES = ("llm", "vlm", "perception", "world-sensor", "belief", "random", "given")


@dataclass(frozen=True)
class Fact:
    """``atom`` is ``value`` according to ``source``; ``evidence`` says why (JSON-compatible:
    a path length, a grasp count, a reachability score, the raw answer of a prompt...)."""

    atom: Atom
    value: bool
    source: str
    evidence: Mapping[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {
            "atom": str(self.atom),
            "value": self.value,
            "source": self.source,
            "evidence": dict(self.evidence),
        }


def state_of(facts: Iterable[Fact]) -> State:
    """The closed-world state of the true facts (later facts about an atom override earlier)."""
    latest: dict[Atom, bool] = {}
    for f in facts:
        latest[f.atom] = f.value
    return State.of(a for a, v in latest.items() if v)
