"""State invariants proved from a domain's actions: groups of atoms of which at most one holds.

In the room domain a portable thing rests on one support, sits in one container or is held,
never two of these at once, and the robot holds at most one thing. No truth assignment over
the atoms forbids ``(on book a)`` and ``(on book b)`` together, but no state the actions can
reach has both. Comparing goals "by meaning" should range over the states a task can be in, so
:func:`ialp.pddl.logic.equivalent` takes an ``admissible`` test, and this module supplies one
built from invariants that the domain's own actions are checked to keep.

A :class:`MutexGroup` is a set of *slots* (a predicate and one of its argument positions). With
``per_owner`` its members, for each object ``o`` of ``owner_type``, are the atoms of the slots'
predicates with ``o`` at the slot's position (``(on o ?)``, ``(in o ?)``, ``(holding o)``);
without it, every atom of the slots whose slot argument is of ``owner_type`` is one member set
(``(holding ?)`` over all items). :func:`mutex_groups` proposes groups of up to three slots and
keeps those that every action preserves (a monotonicity check in the spirit of Helmert's
invariant synthesis, 2009): an action that makes a member true must either require another
member of the same set and delete it, or leave every other member false, because its
precondition requires them false or its effect deletes them. Conditional or quantified adds of
a member are not analysed, and such a group is dropped (sound, not complete).

A proved group holds in every state reachable from an initial state that satisfies it, and
only then: :meth:`Invariants.holding_in` keeps the groups an initial state satisfies (a group
may be kept by every action and still be false at the start).
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from functools import lru_cache

from ialp.pddl.logic import (
    Atom,
    EffectItem,
    Forall,
    ForallEffect,
    Formula,
    Literal,
    Not,
    When,
    conjuncts,
    is_variable,
)
from ialp.pddl.model import ROOT_TYPE, ActionSchema, Domain, TypedObject

__all__ = ["Invariants", "MutexGroup", "Slot", "invariants", "mutex_groups"]

#: The most slots a proposed group has (the room's largest proved group has three).
MAX_SLOTS = 3


@dataclass(frozen=True, order=True)
class Slot:
    """A predicate and the argument position that names the group's owner."""

    predicate: str
    position: int
    arity: int

    def __str__(self) -> str:
        args = ["?o" if i == self.position else "*" for i in range(self.arity)]
        return f"({' '.join([self.predicate, *args])})"


@dataclass(frozen=True)
class MutexGroup:
    """At most one member holds in any reachable state (see the module's docstring)."""

    slots: tuple[Slot, ...]
    owner_type: str
    per_owner: bool = True

    def __str__(self) -> str:
        parts = ", ".join(str(s) for s in self.slots)
        each = "for each" if self.per_owner else "over all"
        return f"at most one of {parts} {each} ?o - {self.owner_type}"


@dataclass(frozen=True)
class _Effects:
    adds: tuple[tuple[Atom, frozenset[str], bool], ...]  # atom, bound variables, conditional
    dels: tuple[tuple[Atom, Mapping[str, str]], ...]  # unconditional deletes, bound var types


def _effects(items: Sequence[EffectItem]) -> _Effects:
    adds: list[tuple[Atom, frozenset[str], bool]] = []
    dels: list[tuple[Atom, Mapping[str, str]]] = []

    def visit(es: Sequence[EffectItem], bound: dict[str, str], cond: bool) -> None:
        for e in es:
            if isinstance(e, Literal):
                if e.positive:
                    adds.append((e.atom, frozenset(bound), cond))
                elif not cond:
                    dels.append((e.atom, dict(bound)))
            elif isinstance(e, When):
                visit(e.effects, bound, True)
            elif isinstance(e, ForallEffect):
                visit(e.effects, {**bound, **{p.name: p.type for p in e.params}}, cond)

    visit(items, {}, False)
    return _Effects(tuple(adds), tuple(dels))


def _negatives(pre: Formula) -> list[tuple[Atom, Mapping[str, str]]]:
    """The atoms the precondition requires false, with the types of quantified variables."""
    out: list[tuple[Atom, Mapping[str, str]]] = []
    for c in conjuncts(pre):
        if isinstance(c, Not) and isinstance(c.arg, Atom):
            out.append((c.arg, {}))
        elif isinstance(c, Forall):
            bound = {p.name: p.type for p in c.params}
            for d in conjuncts(c.body):
                if isinstance(d, Not) and isinstance(d.arg, Atom):
                    out.append((d.arg, bound))
    return out


def _positives(pre: Formula) -> list[Atom]:
    return [c for c in conjuncts(pre) if isinstance(c, Atom)]


class _Checker:
    """Whether one action keeps one candidate group (see the module's docstring)."""

    def __init__(self, domain: Domain, group: MutexGroup) -> None:
        self.domain = domain
        self.group = group
        self.position = {s.predicate: s.position for s in group.slots}
        self.constants = {c.name: c.type for c in domain.constants}

    def _sub(self, t: str, of: str) -> bool:
        return self.domain.is_subtype(t, of)

    def _overlap(self, a: str, b: str) -> bool:
        return self._sub(a, b) or self._sub(b, a)

    def term_type(self, term: str, params: Mapping[str, str]) -> str:
        if is_variable(term):
            return params.get(term, ROOT_TYPE)
        return self.constants.get(term, ROOT_TYPE)

    def member(self, atom: Atom, params: Mapping[str, str]) -> bool:
        """``atom`` (over the action's terms) may be a member of the group."""
        pos = self.position.get(atom.predicate)
        if pos is None:
            return False
        return self._overlap(self.term_type(atom.args[pos], params), self.group.owner_type)

    def same_set(self, a: Atom, b: Atom) -> bool:
        """Members ``a`` and ``b`` belong to one member set (the same owner term)."""
        if not self.group.per_owner:
            return True
        return a.args[self.position[a.predicate]] == b.args[self.position[b.predicate]]

    def covers(
        self, pattern: Atom, bound: Mapping[str, str], slot: Slot, owner: str, params: Mapping
    ) -> bool:
        """The pattern (with ``bound`` variables free) matches every member of ``slot`` in the
        owner's set."""
        if pattern.predicate != slot.predicate:
            return False
        declared = self.domain.predicate(slot.predicate)
        used: set[str] = set()
        for i, arg in enumerate(pattern.args):
            free = arg in bound and arg not in used
            if free:
                used.add(arg)
            if i == slot.position and self.group.per_owner:
                if arg == owner:
                    continue
                if free and self._sub(self.group.owner_type, bound[arg]):
                    continue
                return False
            want = self.group.owner_type if i == slot.position else declared[i].type
            if not (free and self._sub(want, bound[arg])):
                return False
        return True

    def deleted(self, atom: Atom, dels: Sequence[tuple[Atom, Mapping[str, str]]], params) -> bool:
        """``atom`` (over the action's terms) is surely deleted."""
        for d, bound in dels:
            if d.predicate != atom.predicate:
                continue
            if all(
                x == y or (x in bound and self._sub(self.term_type(y, params), bound[x]))
                for x, y in zip(d.args, atom.args, strict=True)
            ) and len({x for x in d.args if x in bound}) == sum(x in bound for x in d.args):
                return True
        return False

    def keeps(self, action: ActionSchema) -> bool:
        params = {p.name: p.type for p in action.params}
        eff = _effects(action.effects)
        adds = [(a, b, c) for a, b, c in eff.adds if self.member(a, params)]
        if not adds:
            return True
        if any(cond or bound for _, bound, cond in adds):
            return False  # conditional or quantified adds of a member: not analysed
        atoms = list(dict.fromkeys(a for a, _, _ in adds))
        for a, b in itertools.combinations(atoms, 2):
            if not self.group.per_owner:
                return False
            oa, ob = a.args[self.position[a.predicate]], b.args[self.position[b.predicate]]
            if oa == ob or is_variable(oa) or is_variable(ob):
                return False  # two members of one set, or owners that may be one object
        required = [r for r in _positives(action.precondition) if self.member(r, params)]
        negatives = _negatives(action.precondition)
        for a in atoms:
            owner = a.args[self.position[a.predicate]]
            mine = [r for r in required if self.same_set(r, a)]
            if mine:
                # the set's one true member is r: it must be the added atom or be deleted
                if not any(r == a or self.deleted(r, eff.dels, params) for r in mine):
                    return False
                continue
            for slot in self.group.slots:
                if self.group.per_owner and slot.arity == 1 and slot.predicate == a.predicate:
                    continue  # the slot's only member in this set is the added atom
                patterns = [*eff.dels, *negatives]
                if not any(self.covers(p, bound, slot, owner, params) for p, bound in patterns):
                    return False
        return True


def _lca(domain: Domain, types: Iterable[str]) -> str:
    chains = [domain.ancestors(t) for t in types]
    common = set(chains[0]).intersection(*chains[1:])
    return next(t for t in chains[0] if t in common)


def mutex_groups(domain: Domain) -> tuple[MutexGroup, ...]:
    """The strongest at-most-one groups of ``domain`` that every action keeps (a group that
    another one implies is left out). Each holds in every state reachable from an initial
    state that satisfies it: see :meth:`Invariants.holding_in`."""
    return _strongest(domain, _proved(domain))


@lru_cache(maxsize=32)
def _proved(domain: Domain) -> tuple[MutexGroup, ...]:
    """Every proposed group that every action keeps (weaker ones included: which of them
    hold depends on the initial state)."""
    changed = [p for p in domain.predicates if p not in domain.static_predicates]
    slots = [
        Slot(p, i, len(domain.predicate(p)))
        for p in changed
        for i in range(len(domain.predicate(p)))
    ]
    added_types: dict[Slot, list[str]] = {s: [] for s in slots}
    for action in domain.actions.values():
        params = {p.name: p.type for p in action.params}
        for atom, _, _ in _effects(action.effects).adds:
            for s in slots:
                if s.predicate == atom.predicate:
                    t = params.get(atom.args[s.position], ROOT_TYPE)
                    added_types[s].append(t)
    proved: list[MutexGroup] = []
    for size in range(1, MAX_SLOTS + 1):
        for combo in itertools.combinations(slots, size):
            if len({s.predicate for s in combo}) < size:
                continue
            types = [t for s in combo for t in added_types[s]]
            if not types:
                continue  # nothing ever becomes true
            owner = _lca(domain, types)
            if any(
                not _overlaps(domain, domain.predicate(s.predicate)[s.position].type, owner)
                for s in combo
            ):
                continue
            for per_owner in (True, False):
                if per_owner and size == 1 and combo[0].arity == 1:
                    continue  # one atom per owner: nothing to say
                group = MutexGroup(combo, owner, per_owner)
                checker = _Checker(domain, group)
                if all(checker.keeps(a) for a in domain.actions.values()):
                    proved.append(group)
    return tuple(proved)


def _strongest(domain: Domain, groups: Sequence[MutexGroup]) -> tuple[MutexGroup, ...]:
    return tuple(g for g in groups if not any(_implies(domain, h, g) for h in groups if h != g))


def _overlaps(domain: Domain, a: str, b: str) -> bool:
    return domain.is_subtype(a, b) or domain.is_subtype(b, a)


def _implies(domain: Domain, big: MutexGroup, small: MutexGroup) -> bool:
    """``big`` says all that ``small`` says: its slots include small's, over the same or more
    owners, and one set for all owners is stronger than one set per owner."""
    return (
        set(small.slots) <= set(big.slots)
        and (small.per_owner or not big.per_owner)
        and domain.is_subtype(small.owner_type, big.owner_type)
    )


@dataclass(frozen=True)
class Invariants:
    """The proved groups over one problem's objects: which sets of atoms can hold together."""

    domain: Domain
    groups: tuple[MutexGroup, ...]
    types: Mapping[str, str]  # object name -> its type

    def _keys(self, atom: Atom) -> list[tuple[int, str]]:
        out = []
        for i, g in enumerate(self.groups):
            for s in g.slots:
                if s.predicate == atom.predicate and s.position < len(atom.args):
                    owner = atom.args[s.position]
                    t = self.types.get(owner)
                    if t is not None and self.domain.is_subtype(t, g.owner_type):
                        out.append((i, owner if g.per_owner else ""))
        return out

    def violations(self, atoms: Iterable[Atom]) -> list[str]:
        """Each group with two or more members true in ``atoms`` (an empty list: consistent)."""
        seen: dict[tuple[int, str], Atom] = {}
        out = []
        for atom in sorted(atoms):
            for key in self._keys(atom):
                if key in seen:
                    out.append(f"{seen[key]} and {atom}: {self.groups[key[0]]}")
                else:
                    seen[key] = atom
        return out

    def admits(self, atoms: Iterable[Atom]) -> bool:
        """No group has two members true in ``atoms`` (for ``equivalent(..., admissible=)``;
        an assignment to some atoms that this admits extends to a state that does, by making
        every other atom false)."""
        seen: set[tuple[int, str]] = set()
        for atom in atoms:
            for key in self._keys(atom):
                if key in seen:
                    return False
                seen.add(key)
        return True

    def holding_in(self, atoms: Iterable[Atom]) -> Invariants:
        """The groups that ``atoms`` (an initial state) satisfies: only they hold in every state
        reachable from it."""
        atoms = list(atoms)
        kept = [g for g in self.groups if replace(self, groups=(g,)).admits(atoms)]
        return replace(self, groups=_strongest(self.domain, kept))


def invariants(domain: Domain, objects: Sequence[TypedObject]) -> Invariants:
    """Every proved group of ``domain`` over ``objects`` (weaker ones included); narrow them to
    those an initial state satisfies with :meth:`Invariants.holding_in` before relying on
    them: a group the actions keep need not hold at the start (in blocksworld "at most one
    block on anything" is kept by every action and false in most problems)."""
    types = {o.name: o.type for o in (*domain.constants, *objects)}
    return Invariants(domain, _proved(domain), types)
