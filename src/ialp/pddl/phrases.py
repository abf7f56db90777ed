"""Phrases: how English asks for a domain's goals and states its facts, declared by the domain.

A domain's metadata file (``NAME.roles.toml``, see :mod:`ialp.pddl.roles`) may list phrases
beside the predicate roles::

    [[phrase]]
    asks = ["put|place|set {x} on|onto {y}", "lift {x} onto|to {y}"]
    means = ["(on ?x ?y)"]

    [[phrase]]
    asks = ["take|bring|carry {x} to {y}", "bring|hand {y} {x}"]
    means = ["(on ?x ?y)", "(and (holding ?x) (at ?y))"]

    [[phrase]]
    states = ["{x} on|upon {y}", "{x} off {y}"]
    means = ["(on ?x ?y)"]

``asks`` patterns are the ways an instruction requests something (the goal); ``states``
patterns the ways it describes how things are now (the relations of the initial state). A
pattern is a sequence of elements separated by spaces: a word, alternatives joined with ``|``
(``put|place``), an optional word ending in ``?`` (``up?``) or a slot ``{name}`` that binds an
object the instruction mentions. ``means`` lists PDDL formulas over the slots (``?x``),
most preferred first: the reader takes the first that is type-correct and reachable, so "take
X to the table" reads as putting it there and "take X to the door" as carrying it to the door.
The patient, the object a later "it" refers to, is the slot named ``x``. A variable that no slot
binds and whose name starts with ``now`` (``?now``) is filled with the object that makes the atom
true in what the robot believes now ("leave {x} where it is" means ``(on ?x ?now)``: as it is).
A meaning ``(now F)`` is ``F`` if the robot believes it holds now and ``(not F)`` if not: "leave
{x} alone" also means ``(now (opened ?x))``, a door kept shut if shut and open if open.
An unbound variable named ``any_`` and a type of the domain (``?any_shelf``) stands for an
object of that type, any of them ("shelve {x}" means ``(on ?x ?any_shelf)``: on a shelf).

Nothing here is English grammar beyond the words a domain lists: a domain of your own
declares its own verbs and prepositions (see docs/domain.md).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

from ialp.errors import DomainError

__all__ = ["ANY", "NOW", "PATIENT", "Phrase", "PhraseElement", "parse_phrases"]

#: The slot a later "it" refers to.
PATIENT = "x"
#: Variables of a meaning that no slot binds and whose name starts with this (``?now``,
#: ``?now2``) stand for whatever makes the atom true in what the robot believes now: "leave
#: the box where it is" means ``(on ?x ?now)``, kept as it is.
NOW = "now"
#: Variables of a meaning that no slot binds and whose name is this and a type
#: (``?any_shelf``) stand for any object of that type.
ANY = "any_"

_SLOT = re.compile(r"\{([a-z][a-z0-9_]*)\}")
_WORD = re.compile(r"[a-z][a-z'-]*")
_VAR = re.compile(r"\?([a-z][a-z0-9_]*)")


@dataclass(frozen=True)
class PhraseElement:
    """One element of a pattern: a slot (``slot`` set) or one of ``words`` (optional when
    ``optional``)."""

    words: tuple[str, ...] = ()
    slot: str = ""
    optional: bool = False

    def __str__(self) -> str:
        if self.slot:
            return "{" + self.slot + "}"
        return "|".join(self.words) + ("?" if self.optional else "")


@dataclass(frozen=True)
class Phrase:
    """One pattern with its meanings. ``kind`` is ``asks`` or ``states``."""

    kind: str
    text: str
    elements: tuple[PhraseElement, ...]
    means: tuple[str, ...]

    @property
    def slots(self) -> tuple[str, ...]:
        return tuple(e.slot for e in self.elements if e.slot)

    def instantiate(self, binding: dict[str, str]) -> tuple[str, ...]:
        """The meanings with the slots replaced by object names."""
        return tuple(_VAR.sub(lambda m: binding.get(m.group(1), m.group(0)), t) for t in self.means)


def _parse_pattern(text: str, where: str) -> tuple[PhraseElement, ...]:
    out = []
    for part in text.lower().split():
        m = _SLOT.fullmatch(part)
        if m:
            out.append(PhraseElement(slot=m.group(1)))
            continue
        optional = part.endswith("?")
        words = tuple(w for w in part.rstrip("?").split("|"))
        if not words or not all(_WORD.fullmatch(w) for w in words):
            raise DomainError(
                f"{where}: {part!r} in pattern {text!r} is not a word, word|word, word? or {{slot}}"
            )
        out.append(PhraseElement(words=words, optional=optional))
    if not any(e.slot for e in out):
        raise DomainError(f"{where}: pattern {text!r} has no {{slot}} for an object")
    slots = [e.slot for e in out if e.slot]
    if len(set(slots)) != len(slots):
        raise DomainError(f"{where}: pattern {text!r} uses a slot twice")
    return tuple(out)


def parse_phrases(
    entries: Any, predicates: dict[str, int], *, source: str = "<roles>"
) -> tuple[Phrase, ...]:
    """The ``[[phrase]]`` entries of a metadata file; ``predicates`` maps each predicate of
    the domain to its arity (a meaning may only use those)."""
    if not isinstance(entries, list):
        raise DomainError(f"{source}: 'phrase' must be an array of tables ([[phrase]])")
    out: list[Phrase] = []
    for i, entry in enumerate(entries, 1):
        where = f"{source}: phrase {i}"
        if not isinstance(entry, dict):
            raise DomainError(f"{where}: must be a table with asks or states, and means")
        unknown = set(entry) - {"asks", "states", "means"}
        if unknown:
            raise DomainError(
                f"{where}: unknown field(s) {', '.join(sorted(unknown))}; accepted: asks, "
                "states, means"
            )
        kinds = [k for k in ("asks", "states") if k in entry]
        if len(kinds) != 1:
            raise DomainError(f"{where}: give exactly one of asks (requests) or states (facts)")
        kind = kinds[0]
        patterns = entry[kind]
        means = entry.get("means")
        if isinstance(means, str):
            means = [means]
        if (
            not isinstance(patterns, list)
            or not patterns
            or not all(isinstance(p, str) for p in patterns)
        ):
            raise DomainError(f"{where}: {kind} must be a non-empty list of pattern strings")
        if not isinstance(means, list) or not means or not all(isinstance(m, str) for m in means):
            raise DomainError(f"{where}: means must be a PDDL formula or a list of them")
        for m in means:
            for pred, arity in _formula_atoms(m):
                if pred not in predicates:
                    from ialp.errors import did_you_mean

                    raise DomainError(
                        f"{where}: means {m!r} uses {pred!r}, not a predicate of the domain"
                        + did_you_mean(pred, predicates)
                    )
                if arity != predicates[pred]:
                    raise DomainError(
                        f"{where}: means {m!r}: {pred} takes {predicates[pred]} argument(s), "
                        f"not {arity}"
                    )
        for p in patterns:
            elements = _parse_pattern(p, where)
            if kind == "asks" and not any(not e.slot and not e.optional for e in elements):
                raise DomainError(f"{where}: an asks pattern needs a word, not only slots: {p!r}")
            slots = {e.slot for e in elements if e.slot}
            for m in means:
                used = {v for v in _VAR.findall(m) if not v.startswith((NOW, ANY))}
                if used - slots:
                    raise DomainError(
                        f"{where}: means {m!r} uses ?{', ?'.join(sorted(used - slots))}, which "
                        f"pattern {p!r} does not bind"
                    )
            out.append(Phrase(kind, p, elements, tuple(means)))
    return tuple(out)


def _formula_atoms(text: str) -> list[tuple[str, int]]:
    """(predicate, arity) of each atom in a formula template (a light scan, no grounding)."""
    out = []
    for m in re.finditer(
        r"\(\s*([a-z][a-z0-9_-]*)((?:\s+\?[a-z0-9_]+|\s+[a-z][a-z0-9_-]*)*)\s*\)", text.lower()
    ):
        name = m.group(1)
        if name in ("and", "or", "not"):
            continue
        out.append((name, len(m.group(2).split())))
    return out
