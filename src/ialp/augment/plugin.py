"""The contract of a predicate plugin: ``evaluate(observation, args, context) -> Fact``.

Promptable predicates (answered by an LLM or VLM) and grounding predicates (computed by
perception) share it; :mod:`ialp.augment.predicates` holds the registry of plugins.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal, Protocol, runtime_checkable

from ialp.facts import Fact
from ialp.observation import Observation
from ialp.pddl.logic import Atom

__all__ = ["Kind", "Predicate", "PredicateContext"]

Kind = Literal["promptable", "grounding"]


@dataclass
class PredicateContext:
    """What a predicate plugin may use beyond the observation (shared within one step)."""

    instruction: str = ""
    history: list[str] = field(default_factory=list)
    backend: Any = None  # ialp.llm Backend for promptable predicates
    vlm: Any = None  # a vision-capable Backend, when configured
    belief: Mapping[Atom, Fact] = field(default_factory=dict)
    #: atoms the domain's action model predicts true after the robot's own successful actions
    #: (from the state it believed), with the action that made each: what a percept marked
    #: ``observed: False`` may fall back on
    predicted: Mapping[Atom, str] = field(default_factory=dict)
    options: dict[str, Any] = field(default_factory=dict)


@runtime_checkable
class Predicate(Protocol):
    """One predicate of the library."""

    name: str
    kind: Kind

    def evaluate(
        self, observation: Observation, args: tuple[str, ...], context: PredicateContext
    ) -> Fact: ...
