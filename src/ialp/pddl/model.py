"""The symbolic core: typed objects, closed-world states, action schemas, ground actions,
domains and problems. Each type lives here and nowhere else."""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

from ialp.errors import DomainError, UnknownNameError
from ialp.pddl.logic import (
    TRUE,
    Atom,
    EffectItem,
    Formula,
    Param,
    effect_to_pddl,
    to_pddl,
)

__all__ = [
    "ROLES",
    "ROOT_TYPE",
    "ActionSchema",
    "Domain",
    "GroundAction",
    "PredicateRole",
    "Problem",
    "State",
    "TypedObject",
]

ROOT_TYPE = "object"


@dataclass(frozen=True, order=True)
class TypedObject:
    """A named object and its (most specific) type."""

    name: str
    type: str = ROOT_TYPE

    def __str__(self) -> str:
        return f"{self.name} - {self.type}"


@dataclass(frozen=True)
class State:
    """A closed-world state: the atoms that are true; every other atom is false."""

    atoms: frozenset[Atom] = frozenset()

    @classmethod
    def of(cls, atoms: Iterable[Atom]) -> State:
        return cls(frozenset(atoms))

    def __contains__(self, atom: object) -> bool:
        return atom in self.atoms

    def __iter__(self):
        return iter(sorted(self.atoms))

    def __len__(self) -> int:
        return len(self.atoms)

    def with_changes(self, add: Iterable[Atom] = (), delete: Iterable[Atom] = ()) -> State:
        """The state with ``delete`` removed, then ``add`` added (PDDL's add-after-delete)."""
        return State((self.atoms - frozenset(delete)) | frozenset(add))

    def restrict(self, predicates: Iterable[str]) -> State:
        """Only the atoms of the given predicates."""
        keep = set(predicates)
        return State(frozenset(a for a in self.atoms if a.predicate in keep))

    def without(self, predicates: Iterable[str]) -> State:
        """The atoms of every predicate except the given ones."""
        drop = set(predicates)
        return State(frozenset(a for a in self.atoms if a.predicate not in drop))

    def to_pddl(self) -> list[str]:
        return [str(a) for a in sorted(self.atoms)]


@dataclass(frozen=True, order=True)
class GroundAction:
    """An action schema applied to objects: ``(grasp paper_box)``."""

    name: str
    args: tuple[str, ...] = ()

    def __str__(self) -> str:
        return f"({' '.join((self.name, *self.args))})"


@dataclass(frozen=True)
class ActionSchema:
    """A lifted PDDL action."""

    name: str
    params: tuple[Param, ...]
    precondition: Formula = TRUE
    effects: tuple[EffectItem, ...] = ()
    comment: str = ""

    @property
    def arity(self) -> int:
        return len(self.params)

    def signature(self) -> str:
        return f"({' '.join([self.name, *(str(p) for p in self.params)])})"

    def to_pddl(self) -> str:
        eff = " ".join(effect_to_pddl(e) for e in self.effects)
        return (
            f"(:action {self.name}\n"
            f"    :parameters ({' '.join(str(p) for p in self.params)})\n"
            f"    :precondition {to_pddl(self.precondition)}\n"
            f"    :effect (and {eff})\n)"
        )


#: Where the planner's side learns a predicate's value (see :class:`PredicateRole`).
ROLES = ("grounding", "sensed", "promptable")


@dataclass(frozen=True)
class PredicateRole:
    """ialp's metadata about one predicate of a domain (from ``<domain>.roles.toml``).

    * ``grounding``: computed by the robot's perception (a path planner for ``find``, a
      segmenter for ``detected``...); ``mechanism`` names it;
    * ``sensed``: read from the robot's own sensors (``mechanism``: ``gripper``,
      ``joint-encoder``...); a vision-language model may answer it from the camera image;
    * ``promptable``: answered by the LLM from the instruction and the actions so far.

    ``gloss`` is an English reading with ``{0}``, ``{1}``... for the arguments (for goal
    scoring); ``declared`` is False for a predicate the metadata does not mention (then
    promptable by default).
    """

    predicate: str
    role: str = "promptable"
    mechanism: str = ""
    gloss: str = ""
    declared: bool = True


@dataclass(frozen=True)
class Domain:
    """A typed PDDL domain. ``types`` maps each type to its parent (``object`` is the root).

    ``roles`` is ialp's metadata about where each predicate's value comes from (read from a
    ``<domain>.roles.toml`` file beside the ``.pddl``; see :mod:`ialp.pddl.roles`); a
    predicate without one is promptable."""

    name: str
    requirements: tuple[str, ...] = ()
    types: Mapping[str, str] = field(default_factory=dict)
    constants: tuple[TypedObject, ...] = ()
    predicates: Mapping[str, tuple[Param, ...]] = field(default_factory=dict)
    actions: Mapping[str, ActionSchema] = field(default_factory=dict)
    source: str = field(default="", compare=False, repr=False)
    text: str = field(default="", compare=False, repr=False)
    roles: Mapping[str, PredicateRole] = field(default_factory=dict, compare=False, repr=False)
    #: How English asks for and states the domain's facts (``ialp.pddl.phrases.Phrase``
    #: values from the ``[[phrase]]`` entries of the metadata file), for reading instructions.
    phrases: tuple[Any, ...] = field(default=(), compare=False, repr=False)

    # --- predicate roles ---
    def role(self, predicate: str) -> PredicateRole:
        """The role of ``predicate`` (promptable, undeclared, when the metadata is silent)."""
        self.predicate(predicate)  # unknown names fail with "did you mean"
        return self.roles.get(predicate) or PredicateRole(predicate, declared=False)

    def with_role(self, role: str) -> tuple[str, ...]:
        """The predicates of ``role``, in the domain's declaration order."""
        if role not in ROLES:
            raise UnknownNameError("predicate role", role, ROLES)
        return tuple(p for p in self.predicates if self.role(p).role == role)

    def __hash__(self) -> int:
        return hash((self.name, tuple(self.actions), tuple(self.predicates)))

    # --- types ---
    def all_types(self) -> list[str]:
        return sorted({ROOT_TYPE, *self.types, *self.types.values()})

    def ancestors(self, type_name: str) -> tuple[str, ...]:
        """``type_name`` and all its supertypes up to ``object``."""
        chain = [type_name]
        seen = {type_name}
        while chain[-1] != ROOT_TYPE:
            parent = self.types.get(chain[-1], ROOT_TYPE)
            if parent in seen:
                raise DomainError(f"type hierarchy has a cycle through {parent!r}")
            chain.append(parent)
            seen.add(parent)
        return tuple(chain)

    def is_subtype(self, type_name: str, of: str) -> bool:
        return of in self.ancestors(type_name)

    def check_type(self, type_name: str) -> str:
        if type_name != ROOT_TYPE and type_name not in self.types:
            raise UnknownNameError("type", type_name, self.all_types())
        return type_name

    def objects_by_type(self, objects: Iterable[TypedObject]) -> dict[str, tuple[str, ...]]:
        """Map every type to the names of the objects (and constants) of it or its subtypes."""
        pools: dict[str, list[str]] = {t: [] for t in self.all_types()}
        for obj in (*self.constants, *objects):
            if obj.type not in pools:
                from ialp.errors import did_you_mean

                raise DomainError(
                    f"object {obj.name}: unknown type {obj.type!r}{did_you_mean(obj.type, pools)}"
                )
            for t in self.ancestors(obj.type):
                if obj.name not in pools[t]:
                    pools[t].append(obj.name)
        return {t: tuple(sorted(v)) for t, v in pools.items()}

    # --- lookups with clear errors ---
    def action(self, name: str) -> ActionSchema:
        try:
            return self.actions[name]
        except KeyError:
            raise UnknownNameError("action", name, self.actions) from None

    def predicate(self, name: str) -> tuple[Param, ...]:
        try:
            return self.predicates[name]
        except KeyError:
            raise UnknownNameError("predicate", name, self.predicates) from None

    @cached_property
    def static_predicates(self) -> frozenset[str]:
        """Predicates that no action changes."""
        from ialp.pddl.logic import ForallEffect, Literal, When

        changed: set[str] = set()

        def visit(items: Sequence[EffectItem]) -> None:
            for e in items:
                if isinstance(e, Literal):
                    changed.add(e.atom.predicate)
                elif isinstance(e, When | ForallEffect):
                    visit(e.effects)

        for a in self.actions.values():
            visit(a.effects)
        return frozenset(set(self.predicates) - changed)


@dataclass(frozen=True)
class Problem:
    """A PDDL problem: objects, the state given as ``:init`` and a goal formula."""

    name: str
    domain_name: str
    objects: tuple[TypedObject, ...]
    init: State
    goal: Formula = TRUE
    source: str = field(default="", compare=False, repr=False)
