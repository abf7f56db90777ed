"""Formulas, effects and atoms: the logic that PDDL preconditions, effects and goals are made of.

One class hierarchy serves lifted formulas (with ``?variables``, in action schemas) and ground
ones (in states, goals and ground actions). :func:`ground` substitutes variables, expands
quantifiers over the objects and resolves equality, so that evaluating a ground formula on a
state is a few set look-ups.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field

__all__ = [
    "FALSE",
    "TRUE",
    "And",
    "Atom",
    "CondLiteral",
    "EffectItem",
    "Equals",
    "Exists",
    "Forall",
    "ForallEffect",
    "Formula",
    "Imply",
    "Literal",
    "Not",
    "Or",
    "Param",
    "When",
    "atoms_of",
    "compile_formula",
    "conjuncts",
    "equivalent",
    "ground",
    "ground_effects",
    "holds",
    "is_variable",
    "substitute",
    "to_pddl",
    "unmet",
]


def is_variable(term: str) -> bool:
    return term.startswith("?")


@dataclass(frozen=True)
class Param:
    """A typed parameter or quantified variable, e.g. ``?obj - item``."""

    name: str
    type: str = "object"

    def __str__(self) -> str:  # untyped domains write no "- object"
        return self.name if self.type == "object" else f"{self.name} - {self.type}"


class Formula:
    """Base of all formulas. Subclasses are frozen dataclasses (hashable values)."""

    __slots__ = ()

    def __str__(self) -> str:
        return to_pddl(self)


@dataclass(frozen=True, order=True)
class Atom(Formula):
    """A predicate applied to terms: ``(on paper_box wooden_table)``."""

    predicate: str
    args: tuple[str, ...] = ()
    _hash: int = field(default=0, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_hash", hash((self.predicate, self.args)))

    def __hash__(self) -> int:  # atoms are hashed constantly: compute once
        return self._hash

    def __str__(self) -> str:
        return f"({' '.join((self.predicate, *self.args))})"


@dataclass(frozen=True)
class Equals(Formula):
    left: str
    right: str


@dataclass(frozen=True)
class Not(Formula):
    arg: Formula


@dataclass(frozen=True)
class And(Formula):
    args: tuple[Formula, ...] = ()


@dataclass(frozen=True)
class Or(Formula):
    args: tuple[Formula, ...] = ()


@dataclass(frozen=True)
class Imply(Formula):
    cond: Formula
    then: Formula


@dataclass(frozen=True)
class Forall(Formula):
    params: tuple[Param, ...]
    body: Formula


@dataclass(frozen=True)
class Exists(Formula):
    params: tuple[Param, ...]
    body: Formula


TRUE: Formula = And(())
FALSE: Formula = Or(())


# --- effects -------------------------------------------------------------------------------


@dataclass(frozen=True)
class Literal:
    """Add (``positive``) or delete an atom."""

    atom: Atom
    positive: bool = True

    def __str__(self) -> str:
        return str(self.atom) if self.positive else f"(not {self.atom})"


@dataclass(frozen=True)
class When:
    """A conditional effect: ``(when COND EFFECTS)``."""

    cond: Formula
    effects: tuple[EffectItem, ...]


@dataclass(frozen=True)
class ForallEffect:
    """A universally quantified effect: ``(forall (?x - t) EFFECTS)``."""

    params: tuple[Param, ...]
    effects: tuple[EffectItem, ...]


EffectItem = Literal | When | ForallEffect


@dataclass(frozen=True)
class CondLiteral:
    """A ground effect literal and the ground condition under which it happens."""

    cond: Formula
    literal: Literal


# --- substitution and grounding ------------------------------------------------------------


def _sub(term: str, binding: Mapping[str, str]) -> str:
    return binding.get(term, term)


def substitute(f: Formula, binding: Mapping[str, str]) -> Formula:
    """Replace variables by the objects ``binding`` maps them to (quantifiers kept)."""
    if isinstance(f, Atom):
        return Atom(f.predicate, tuple(_sub(a, binding) for a in f.args))
    if isinstance(f, Equals):
        return Equals(_sub(f.left, binding), _sub(f.right, binding))
    if isinstance(f, Not):
        return Not(substitute(f.arg, binding))
    if isinstance(f, And):
        return And(tuple(substitute(a, binding) for a in f.args))
    if isinstance(f, Or):
        return Or(tuple(substitute(a, binding) for a in f.args))
    if isinstance(f, Imply):
        return Imply(substitute(f.cond, binding), substitute(f.then, binding))
    if isinstance(f, Forall | Exists):
        inner = {k: v for k, v in binding.items() if k not in {p.name for p in f.params}}
        return type(f)(f.params, substitute(f.body, inner))
    raise TypeError(f"not a formula: {f!r}")


def _bindings(
    params: Sequence[Param], objects_of: Mapping[str, Sequence[str]]
) -> Iterable[dict[str, str]]:
    pools = [objects_of.get(p.type, ()) for p in params]
    for combo in itertools.product(*pools):
        yield {p.name: o for p, o in zip(params, combo, strict=True)}


def _simplify_and(parts: Iterable[Formula]) -> Formula:
    out: list[Formula] = []
    for p in parts:
        if p == FALSE:
            return FALSE
        if isinstance(p, And):
            out.extend(p.args)
        else:
            out.append(p)
    return out[0] if len(out) == 1 else And(tuple(out))


def _simplify_or(parts: Iterable[Formula]) -> Formula:
    out: list[Formula] = []
    for p in parts:
        if p == TRUE:
            return TRUE
        if isinstance(p, Or):
            out.extend(p.args)
        else:
            out.append(p)
    return out[0] if len(out) == 1 else Or(tuple(out))


def ground(
    f: Formula, binding: Mapping[str, str], objects_of: Mapping[str, Sequence[str]]
) -> Formula:
    """Ground ``f``: substitute, expand quantifiers over ``objects_of[type]``, resolve ``=``.

    The result contains only atoms, ``Not``, ``And`` and ``Or`` and is simplified
    (``TRUE``/``FALSE`` folded away), so that it can be evaluated quickly.
    """
    if isinstance(f, Atom):
        return Atom(f.predicate, tuple(_sub(a, binding) for a in f.args))
    if isinstance(f, Equals):
        return TRUE if _sub(f.left, binding) == _sub(f.right, binding) else FALSE
    if isinstance(f, Not):
        inner = ground(f.arg, binding, objects_of)
        if inner == TRUE:
            return FALSE
        if inner == FALSE:
            return TRUE
        if isinstance(inner, Not):
            return inner.arg
        return Not(inner)
    if isinstance(f, And):
        return _simplify_and(ground(a, binding, objects_of) for a in f.args)
    if isinstance(f, Or):
        return _simplify_or(ground(a, binding, objects_of) for a in f.args)
    if isinstance(f, Imply):
        return ground(Or((Not(f.cond), f.then)), binding, objects_of)
    if isinstance(f, Forall):
        return _simplify_and(
            ground(f.body, {**binding, **b}, objects_of) for b in _bindings(f.params, objects_of)
        )
    if isinstance(f, Exists):
        return _simplify_or(
            ground(f.body, {**binding, **b}, objects_of) for b in _bindings(f.params, objects_of)
        )
    raise TypeError(f"not a formula: {f!r}")


def ground_effects(
    effects: Sequence[EffectItem],
    binding: Mapping[str, str],
    objects_of: Mapping[str, Sequence[str]],
    cond: Formula = TRUE,
) -> list[CondLiteral]:
    """Flatten effects into ground literals, each with the condition that must hold before."""
    out: list[CondLiteral] = []
    for e in effects:
        if isinstance(e, Literal):
            atom = Atom(e.atom.predicate, tuple(_sub(a, binding) for a in e.atom.args))
            out.append(CondLiteral(cond, Literal(atom, e.positive)))
        elif isinstance(e, When):
            c = _simplify_and((cond, ground(e.cond, binding, objects_of)))
            if c != FALSE:
                out.extend(ground_effects(e.effects, binding, objects_of, c))
        elif isinstance(e, ForallEffect):
            for b in _bindings(e.params, objects_of):
                out.extend(ground_effects(e.effects, {**binding, **b}, objects_of, cond))
        else:
            raise TypeError(f"not an effect: {e!r}")
    return out


# --- evaluation ----------------------------------------------------------------------------


def holds(f: Formula, atoms: frozenset[Atom] | set[Atom]) -> bool:
    """Evaluate a *ground* formula (see :func:`ground`) in a closed-world set of atoms."""
    if isinstance(f, Atom):
        return f in atoms
    if isinstance(f, Not):
        return not holds(f.arg, atoms)
    if isinstance(f, And):
        return all(holds(a, atoms) for a in f.args)
    if isinstance(f, Or):
        return any(holds(a, atoms) for a in f.args)
    if isinstance(f, Equals):
        return f.left == f.right
    raise TypeError(f"cannot evaluate a lifted formula: {to_pddl(f)}")


def conjuncts(f: Formula) -> tuple[Formula, ...]:
    """The top-level conjuncts of ``f`` (``f`` itself when it is not a conjunction)."""
    return f.args if isinstance(f, And) else (f,)


def unmet(f: Formula, atoms: frozenset[Atom] | set[Atom]) -> tuple[Formula, ...]:
    """The top-level conjuncts of a ground formula that are false in ``atoms``."""
    return tuple(c for c in conjuncts(f) if not holds(c, atoms))


def atoms_of(f: Formula) -> set[Atom]:
    """All atoms mentioned in a formula."""
    if isinstance(f, Atom):
        return {f}
    if isinstance(f, Not):
        return atoms_of(f.arg)
    if isinstance(f, And | Or):
        return set().union(*(atoms_of(a) for a in f.args)) if f.args else set()
    if isinstance(f, Imply):
        return atoms_of(f.cond) | atoms_of(f.then)
    if isinstance(f, Forall | Exists):
        return atoms_of(f.body)
    return set()


def equivalent(
    a: Formula,
    b: Formula,
    *,
    max_atoms: int = 18,
    admissible: Callable[[frozenset[Atom]], bool] | None = None,
) -> bool:
    """Whether two ground formulas hold in exactly the same states (by meaning, not form).

    Decided over every truth assignment to the atoms either mentions; ``(and p q)`` equals
    ``(and q p)``, ``(not (not p))`` equals ``p``, and ``(not p)`` differs from ``p``. With
    ``admissible``, only the assignments it accepts count (the set of atoms true in each), for
    example those the domain's invariants allow (:mod:`ialp.pddl.invariants`): then
    ``(on x b)`` equals ``(and (on x b) (not (on x a)))``. Raises ``ValueError`` for formulas
    with variables or more than ``max_atoms`` atoms together."""
    atoms = sorted(atoms_of(a) | atoms_of(b))
    if any(is_variable(t) for atom in atoms for t in atom.args):
        raise ValueError("equivalent() compares ground formulas only")
    if len(atoms) > max_atoms:
        raise ValueError(f"{len(atoms)} atoms are too many to compare (at most {max_atoms})")
    for mask in range(1 << len(atoms)):
        true = frozenset(x for i, x in enumerate(atoms) if mask >> i & 1)
        if admissible is not None and not admissible(true):
            continue
        if holds(a, true) != holds(b, true):
            return False
    return True


def compile_formula(f: Formula) -> Callable[[frozenset[Atom]], bool]:
    """Compile a ground formula into a Python function of a set of atoms (fast :func:`holds`)."""
    names: dict[Atom, str] = {}

    def expr(g: Formula) -> str:
        if isinstance(g, Atom):
            if g not in names:
                names[g] = f"_a{len(names)}"
            return f"({names[g]} in S)"
        if isinstance(g, Not):
            return f"(not {expr(g.arg)})"
        if isinstance(g, And):
            return "(" + " and ".join(expr(a) for a in g.args) + ")" if g.args else "True"
        if isinstance(g, Or):
            return "(" + " or ".join(expr(a) for a in g.args) + ")" if g.args else "False"
        if isinstance(g, Equals):
            return "True" if g.left == g.right else "False"
        raise TypeError(f"cannot compile a lifted formula: {to_pddl(g)}")

    body = expr(f)
    namespace: dict[str, object] = {v: k for k, v in names.items()}
    exec(f"def _holds(S):\n    return {body}\n", namespace)
    return namespace["_holds"]  # type: ignore[return-value]


# --- printing ------------------------------------------------------------------------------


def _params(params: Sequence[Param]) -> str:
    return " ".join(str(p) for p in params)


def to_pddl(f: Formula) -> str:
    """PDDL text of a formula."""
    if isinstance(f, Atom):
        return str(f)
    if isinstance(f, Equals):
        return f"(= {f.left} {f.right})"
    if isinstance(f, Not):
        return f"(not {to_pddl(f.arg)})"
    if isinstance(f, And):
        return f"(and {' '.join(to_pddl(a) for a in f.args)})" if f.args else "(and)"
    if isinstance(f, Or):
        return f"(or {' '.join(to_pddl(a) for a in f.args)})" if f.args else "(or)"
    if isinstance(f, Imply):
        return f"(imply {to_pddl(f.cond)} {to_pddl(f.then)})"
    if isinstance(f, Forall):
        return f"(forall ({_params(f.params)}) {to_pddl(f.body)})"
    if isinstance(f, Exists):
        return f"(exists ({_params(f.params)}) {to_pddl(f.body)})"
    raise TypeError(f"not a formula: {f!r}")


def effect_to_pddl(e: EffectItem) -> str:
    if isinstance(e, Literal):
        return str(e)
    if isinstance(e, When):
        return f"(when {to_pddl(e.cond)} {_effects_to_pddl(e.effects)})"
    if isinstance(e, ForallEffect):
        return f"(forall ({_params(e.params)}) {_effects_to_pddl(e.effects)})"
    raise TypeError(f"not an effect: {e!r}")


def _effects_to_pddl(effects: Sequence[EffectItem]) -> str:
    if len(effects) == 1:
        return effect_to_pddl(effects[0])
    return f"(and {' '.join(effect_to_pddl(e) for e in effects)})"
