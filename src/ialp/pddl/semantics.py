"""Execution semantics of a domain over a fixed set of objects.

:class:`Semantics` grounds every action once (quantifiers expanded, equality resolved), so
checking applicability in a state is a handful of set look-ups and enumerating all applicable
ground actions of the room domain takes well under a millisecond.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from functools import lru_cache

from ialp.errors import ActionError
from ialp.pddl.logic import (
    FALSE,
    TRUE,
    Atom,
    CondLiteral,
    Formula,
    Not,
    compile_formula,
    ground,
    ground_effects,
    to_pddl,
    unmet,
)
from ialp.pddl.model import Domain, GroundAction, State, TypedObject

__all__ = ["Check", "GroundInfo", "Semantics", "describe_unmet"]


@dataclass(frozen=True)
class GroundInfo:
    """A ground action with its ground precondition and effects (and compiled forms of both)."""

    action: GroundAction
    precondition: Formula
    effects: tuple[CondLiteral, ...]
    test: Callable[[frozenset[Atom]], bool] = field(repr=False, compare=False, default=None)  # type: ignore[assignment]
    adds: frozenset[Atom] = field(repr=False, compare=False, default=frozenset())
    dels: frozenset[Atom] = field(repr=False, compare=False, default=frozenset())
    conditional: tuple[tuple[Callable[[frozenset[Atom]], bool], Atom, bool], ...] = field(
        repr=False, compare=False, default=()
    )

    @classmethod
    def build(
        cls, action: GroundAction, pre: Formula, effects: tuple[CondLiteral, ...]
    ) -> GroundInfo:
        adds = frozenset(c.literal.atom for c in effects if c.cond == TRUE and c.literal.positive)
        dels = frozenset(
            c.literal.atom for c in effects if c.cond == TRUE and not c.literal.positive
        )
        compiled: dict[Formula, Callable[[frozenset[Atom]], bool]] = {}
        cond = []
        for c in effects:
            if c.cond != TRUE:
                if c.cond not in compiled:
                    compiled[c.cond] = compile_formula(c.cond)
                cond.append((compiled[c.cond], c.literal.atom, c.literal.positive))
        return cls(action, pre, effects, compile_formula(pre), adds, dels, tuple(cond))


def describe_unmet(f: Formula) -> str:
    """Human text for an unmet precondition: ``(reachable box) is false``."""
    if isinstance(f, Atom):
        return f"{f} is false"
    if isinstance(f, Not) and isinstance(f.arg, Atom):
        return f"{f.arg} is true"
    return f"{to_pddl(f)} does not hold"


@dataclass(frozen=True)
class Check:
    """The verdict of an applicability check; ``unmet`` lists the failed preconditions."""

    action: GroundAction
    unmet: tuple[Formula, ...] = ()

    @property
    def ok(self) -> bool:
        return not self.unmet

    def __bool__(self) -> bool:
        return self.ok

    def reason(self) -> str:
        if self.ok:
            return f"{self.action} is executable"
        return f"{self.action} is not executable: " + "; ".join(
            describe_unmet(u) for u in self.unmet
        )


class Semantics:
    """Ground semantics of ``domain`` over ``objects`` (constants are added automatically)."""

    def __init__(self, domain: Domain, objects: Iterable[TypedObject]):
        self.domain = domain
        self.objects: tuple[TypedObject, ...] = tuple(sorted(set(objects)))
        self.object_types = {o.name: o.type for o in (*domain.constants, *self.objects)}
        self.pools = domain.objects_by_type(self.objects)
        self._infos: dict[GroundAction, GroundInfo] = {}
        self._order: list[GroundAction] = []
        for schema in domain.actions.values():
            pools = [self.pools.get(p.type, ()) for p in schema.params]
            for combo in _product(pools):
                binding = {p.name: o for p, o in zip(schema.params, combo, strict=True)}
                ga = GroundAction(schema.name, tuple(combo))
                pre = ground(schema.precondition, binding, self.pools)
                effs = tuple(ground_effects(schema.effects, binding, self.pools))
                self._infos[ga] = GroundInfo.build(ga, pre, effs)
                self._order.append(ga)
        # actions whose precondition is statically false can never run
        self._candidates = [a for a in self._order if self._infos[a].precondition != FALSE]

    # --- lookups ---
    @property
    def ground_actions(self) -> list[GroundAction]:
        return list(self._order)

    def info(self, action: GroundAction) -> GroundInfo:
        try:
            return self._infos[action]
        except KeyError:
            raise ActionError(self._why_not_ground(action)) from None

    def _why_not_ground(self, action: GroundAction) -> str:
        from ialp.errors import did_you_mean

        if action.name not in self.domain.actions:
            return f"unknown action {action.name!r}{did_you_mean(action.name, self.domain.actions)}"
        schema = self.domain.actions[action.name]
        if len(action.args) != schema.arity:
            return (
                f"{action.name} takes {schema.arity} argument(s) {schema.signature()}, "
                f"got {len(action.args)}"
            )
        for arg, p in zip(action.args, schema.params, strict=True):
            if arg not in self.object_types:
                return f"unknown object {arg!r}{did_you_mean(arg, self.object_types)}"
            if not self.domain.is_subtype(self.object_types[arg], p.type):
                return (
                    f"{action.name}: {arg} is a {self.object_types[arg]}, "
                    f"but {p.name} must be a {p.type}"
                )
        return f"{action} is not a ground action of domain {self.domain.name}"

    # --- semantics ---
    def check(self, state: State, action: GroundAction) -> Check:
        """Which preconditions of ``action`` fail in ``state`` (empty when executable)."""
        info = self.info(action)
        if info.test(state.atoms):
            return Check(action)
        return Check(action, unmet(info.precondition, state.atoms))

    applicable = check

    def is_applicable(self, state: State, action: GroundAction) -> bool:
        return self.info(action).test(state.atoms)

    def apply(self, state: State, action: GroundAction, *, check: bool = True) -> State:
        """The successor state; raises :class:`ActionError` if ``action`` is not applicable."""
        info = self.info(action)
        if check and not info.test(state.atoms):
            raise ActionError(Check(action, unmet(info.precondition, state.atoms)).reason())
        return self._apply(state, info)

    @staticmethod
    def _apply(state: State, info: GroundInfo) -> State:
        atoms = state.atoms
        add = info.adds
        delete = info.dels
        if info.conditional:  # conditions are evaluated in the state before the action
            add = set(add)
            delete = set(delete)
            for test, atom, positive in info.conditional:
                if test(atoms):
                    (add if positive else delete).add(atom)
        if not add and not delete:
            return state
        new = (atoms - delete) | add
        return state if new == atoms else State(new)

    def applicable_actions(self, state: State) -> list[GroundAction]:
        """All ground actions whose preconditions hold in ``state``, in a stable order."""
        atoms = state.atoms
        infos = self._infos
        return [a for a in self._candidates if infos[a].test(atoms)]

    def successors(self, state: State) -> list[tuple[GroundAction, State]]:
        """``(action, successor)`` for every applicable action that changes the state."""
        out = []
        for a in self.applicable_actions(state):
            nxt = self._apply(state, self._infos[a])
            if nxt is not state and nxt != state:
                out.append((a, nxt))
        return out

    def changes(self, state: State, action: GroundAction) -> bool:
        """Whether executing ``action`` would change ``state`` (False for a no-op)."""
        return self._apply(state, self.info(action)) != state

    def validate(self, action: GroundAction) -> GroundAction:
        self.info(action)
        return action

    def atoms_possible(self) -> list[Atom]:
        """Every ground atom over the objects (for writers and simulators)."""
        out = []
        for name, params in self.domain.predicates.items():
            for combo in _product([self.pools.get(p.type, ()) for p in params]):
                out.append(Atom(name, tuple(combo)))
        return out


def _product(pools: Sequence[Sequence[str]]) -> Iterable[tuple[str, ...]]:
    import itertools

    return itertools.product(*pools)


@lru_cache(maxsize=64)
def semantics_for(domain: Domain, objects: tuple[TypedObject, ...]) -> Semantics:
    """A cached :class:`Semantics` (grounding happens once per domain and object set)."""
    return Semantics(domain, objects)
