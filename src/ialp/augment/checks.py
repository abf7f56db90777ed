"""Which predicate/object pairs the robot must check this step.

:func:`select_checks` asks the LLM, with a prompt shaped like the IALP paper's "decide which
predicates will be used" prompt (in ialp's words): the instruction, the objects, the domain's
predicates and actions, and the answer format (one atom per line). Each line of the answer is
read as atoms and checked against the domain (predicate, arity, known objects, types); the
valid atoms are kept and every other line is recorded with the reason, never dropped.

:func:`default_checks` is the deterministic alternative that needs no LLM: every grounding
predicate over the task objects, the domain's binary promptable predicates (the room's
``on``/``in``) of the object with its related and other objects, and its sensed unary
predicates (``holding``, ``opened``) of every task object they fit. The roles come from the
domain's metadata (:mod:`ialp.pddl.roles`).
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from itertools import product
from typing import Any

from ialp.augment.embed import normalise_name
from ialp.augment.goal import gbnf_literal, predicate_lines
from ialp.augment.objects import ExtractedObjects, ObjectExtraction, TaskObjects
from ialp.errors import ConfigError, DomainError, ParseError
from ialp.llm import Backend, Completion, Message, Prompt
from ialp.pddl.logic import Atom, to_pddl
from ialp.pddl.model import Domain, TypedObject
from ialp.pddl.parser import parse_formula
from ialp.pddl.text import strip_wrappers

__all__ = [
    "CheckSelection",
    "InvalidCheck",
    "check_grammar",
    "check_prompt",
    "default_checks",
    "parse_checks",
    "select_checks",
]


PROMPT = """You decide what a robot has to check to know the current state of its task. \
Using the predicates and objects below, list every fact that must be checked so that the \
robot can choose its best next action. Do not say whether a fact is true: only list it. A \
predicate may be used many times. Write one fact per line in PDDL form and nothing else, \
without a markdown code fence.

Instruction: {instruction}
Objects (each ?obj can be any of them): {objects}

The predicates:
\"\"\"
{predicates}
\"\"\"

The actions and what they need:
\"\"\"
{actions}
\"\"\"

Answer in this form:
\"\"\"
(on cup table)
(holding cup)
...
\"\"\""""


def _action_lines(domain: Domain) -> list[str]:
    out = []
    for a in domain.actions.values():
        pre = to_pddl(a.precondition)
        out.append(a.signature() + ("" if pre == "(and)" else f" needs {pre}"))
    return out


def check_prompt(
    instruction: str, domain: Domain, objects: Sequence[TypedObject]
) -> tuple[Message, ...]:
    """The check-selection prompt (one user turn)."""
    if not isinstance(instruction, str) or not instruction.strip():
        raise ConfigError("the instruction must be a non-empty string")
    if not objects:
        raise ConfigError("select_checks needs the task's objects; none were given")
    text = PROMPT.format(
        instruction=instruction.strip(),
        objects=", ".join(f"{o.name} ({o.type})" for o in objects),
        predicates="\n".join(predicate_lines(domain)),
        actions="\n".join(_action_lines(domain)),
    )
    return (Message("user", text),)


def check_grammar(domain: Domain, objects: Sequence[TypedObject], *, max_lines: int = 24) -> str:
    """GBNF for 1..``max_lines`` lines, each one typed atom of the domain over ``objects``."""
    if not isinstance(max_lines, int) or max_lines < 1:
        raise ConfigError(f"max_lines must be an integer >= 1, got {max_lines!r}")
    pools = domain.objects_by_type(objects)
    type_rules: dict[str, str] = {}
    atoms = []
    for name, params in domain.predicates.items():
        if not all(pools.get(p.type) for p in params):
            continue
        parts = [gbnf_literal("(" + name)]
        for p in params:
            rule = type_rules.setdefault(
                p.type,
                f"t{len(type_rules)}-" + (re.sub(r"[^a-z0-9]+", "-", p.type) or "x"),
            )
            parts += [gbnf_literal(" "), rule]
        atoms.append(" ".join([*parts, gbnf_literal(")")]))
    if not atoms:
        raise ConfigError("no predicate of the domain can be applied to the given objects")
    lines = [
        f'root ::= atom ("\\n" atom){{0,{max_lines - 1}}}',
        "atom ::= " + " | ".join(atoms),
    ]
    for t, rule in type_rules.items():
        lines.append(f"{rule} ::= " + " | ".join(gbnf_literal(n) for n in pools[t]))
    return "\n".join(lines) + "\n"


@dataclass(frozen=True)
class InvalidCheck:
    """One line (or part of one) of the answer that is not a usable atom, and why."""

    text: str
    reason: str
    line: int

    def to_dict(self) -> dict[str, Any]:
        return {"text": self.text, "reason": self.reason, "line": self.line}


@dataclass(frozen=True)
class CheckSelection:
    """The result of :func:`select_checks`: the valid atoms (de-duplicated, in answer order),
    the rejected lines with reasons, the raw answer, and the completions used. ``issue`` is
    set when the answer was cut off or empty."""

    atoms: tuple[Atom, ...]
    invalid: tuple[InvalidCheck, ...]
    text: str
    prompt: Prompt
    completions: tuple[Completion, ...]
    issue: str | None = None
    constrained: bool = False

    @property
    def ok(self) -> bool:
        """At least one valid atom."""
        return bool(self.atoms)

    def to_dict(self) -> dict[str, Any]:
        return {
            "atoms": [str(a) for a in self.atoms],
            "invalid": [i.to_dict() for i in self.invalid],
            "text": self.text,
            "issue": self.issue,
            "constrained": self.constrained,
            "completions": [c.to_dict() for c in self.completions],
        }


_BULLET = re.compile(r"^\s*(?:[-*•]|\d+[.)])\s+")
_GROUP = re.compile(r"\([^()]*\)")
_FORMULA_LABEL = re.compile(r"^goal:\s*")  # the formula parser labels its messages "goal:"
_CALL = re.compile(r"^([A-Za-z][\w\-]*)\s*\(([^()]*)\)$")


def _line_atoms(line: str) -> list[str] | None:
    """The atom texts of one answer line, or None when the line is not made of atoms."""
    t = _BULLET.sub("", line).strip().rstrip(".,;").strip()
    m = _CALL.match(t)
    if m:  # on(paper_box, wooden_table)
        return [f"({m.group(1)} {m.group(2).replace(',', ' ')})"]
    groups = _GROUP.findall(t)
    rest = _GROUP.sub(" ", t).replace(",", " ").strip()
    if not groups or rest:
        return None
    return groups


def parse_checks(
    text: str, domain: Domain, objects: Sequence[TypedObject]
) -> tuple[tuple[Atom, ...], tuple[InvalidCheck, ...]]:
    """Read an answer into valid atoms and rejected lines (with the parser's reason)."""
    atoms: dict[Atom, None] = {}
    invalid: list[InvalidCheck] = []
    for number, raw in enumerate(strip_wrappers(text).splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("```") or line in ('"""', "..."):
            continue
        parts = _line_atoms(line)
        if parts is None:
            invalid.append(
                InvalidCheck(line, "not an atom; expected e.g. (on paper_box wooden_table)", number)
            )
            continue
        for part in parts:
            try:
                f = parse_formula(part, domain, objects, source="<check>")
            except (ParseError, DomainError) as e:
                reason = getattr(e, "reason", None) or str(e)
                invalid.append(InvalidCheck(part, _FORMULA_LABEL.sub("", reason), number))
                continue
            if not isinstance(f, Atom):
                invalid.append(
                    InvalidCheck(part, "a check is a single atom, not a formula", number)
                )
                continue
            atoms.setdefault(f)
    return tuple(atoms), tuple(invalid)


def select_checks(
    backend: Backend,
    instruction: str,
    domain: Domain,
    objects: Sequence[TypedObject],
    *,
    seed: int = 0,
    constrained: bool = False,
    temperature: float = 0.0,
    max_tokens: int = 256,
    max_lines: int = 24,
) -> CheckSelection:
    """Ask ``backend`` which atoms must be checked (one ``generate`` call).

    ``constrained=True`` generates under :func:`check_grammar` (only typed atoms, one per
    line); by default the answer is free text, read line by line with :func:`parse_checks`.
    """
    prompt = check_prompt(instruction, domain, objects)
    grammar = check_grammar(domain, objects, max_lines=max_lines) if constrained else None
    completions = backend.generate(
        prompt,
        n=1,
        max_tokens=max_tokens,
        temperature=temperature,
        grammar=grammar,
        seed=seed,
    )
    c = completions[0]
    text = c.text
    issue = c.issue
    body = text
    trailing: list[InvalidCheck] = []
    if c.finish_reason == "length" and "\n" in text:
        # the last line was cut off: record it as such instead of parsing half an atom
        body, last = text.rsplit("\n", 1)
        if last.strip():
            trailing.append(
                InvalidCheck(last.strip(), "cut off at the token limit", body.count("\n") + 2)
            )
    atoms, invalid = parse_checks(body, domain, objects)
    return CheckSelection(
        atoms,
        invalid + tuple(trailing),
        text,
        prompt,
        tuple(completions),
        issue=issue,
        constrained=constrained,
    )


def _fits(domain: Domain, obj: TypedObject, type_name: str) -> bool:
    return domain.is_subtype(obj.type, type_name)


def _typed_atom(domain: Domain, name: str, args: Sequence[TypedObject]) -> Atom | None:
    params = domain.predicates.get(name)
    if params is None or len(params) != len(args):
        return None
    if not all(_fits(domain, o, p.type) for o, p in zip(args, params, strict=True)):
        return None
    return Atom(name, tuple(o.name for o in args))


def _roles(
    extraction: TaskObjects | ObjectExtraction | ExtractedObjects, objects: Sequence[TypedObject]
) -> tuple[TypedObject | None, list[TypedObject]]:
    """The object and its partners (related, then others) as world objects."""
    if isinstance(extraction, TaskObjects):
        partners = [extraction.related] if extraction.related is not None else []
        return extraction.object, [*partners, *extraction.others]
    if isinstance(extraction, ObjectExtraction):
        if extraction.objects is None:
            return None, []
        extracted = extraction.objects
    elif isinstance(extraction, ExtractedObjects):
        extracted = extraction
    else:
        raise ConfigError(
            "default_checks() takes TaskObjects (from ground_objects), an ObjectExtraction or "
            f"ExtractedObjects, got {type(extraction).__name__}"
        )
    by_words: dict[str, TypedObject] = {}
    for o in objects:
        by_words.setdefault(normalise_name(o.name), o)

    def find(name: str) -> TypedObject | None:
        return by_words.get(normalise_name(name)) if name else None

    partner_names = [extracted.related_object_name, *extracted.other_object_names]
    partners = [p for p in (find(n) for n in partner_names) if p is not None]
    return find(extracted.object_name), partners


def default_checks(
    domain: Domain,
    objects: Sequence[TypedObject],
    extraction: TaskObjects | ObjectExtraction | ExtractedObjects,
    *,
    grounding: Iterable[str] | None = None,
    grounding_only: bool = False,
) -> tuple[Atom, ...]:
    """A deterministic set of checks (no LLM), in a fixed order without duplicates:

    1. every grounding predicate (default: the domain's, :meth:`Domain.with_role`) over
       ``objects``, every type-correct argument tuple;
    2. each binary promptable predicate (the room's ``on``/``in``) of the object with the
       related object, then with each other object;
    3. each unary sensed predicate (``holding``, ``opened``) of the object, then of every
       other object it fits.

    ``grounding_only=True`` stops after 1. An atom whose types do not fit the predicate is
    not a check (e.g. ``opened`` of a table). The roles come from ``extraction``: best a
    :class:`~ialp.augment.objects.TaskObjects` (the matcher's result); a raw extraction's
    names are looked up among ``objects`` by equal name only ("cloth_hanger" finds no
    ``coat_stand``), so its relations may be missing.
    """
    objs = list(dict.fromkeys(objects))
    obj, partners = _roles(extraction, objs)
    names = list(domain.with_role("grounding") if grounding is None else grounding)
    if grounding is not None:
        for n in names:
            domain.predicate(n)  # UnknownNameError with did-you-mean
    out: dict[Atom, None] = {}

    def add(atom: Atom | None) -> None:
        if atom is not None:
            out.setdefault(atom)

    for name in names:
        params = domain.predicates.get(name)
        if params is None:
            continue
        for args in product(objs, repeat=len(params)):
            add(_typed_atom(domain, name, args))
    if grounding_only:
        return tuple(out)
    relations = [p for p in domain.with_role("promptable") if len(domain.predicates[p]) == 2]
    sensed = [p for p in domain.with_role("sensed") if len(domain.predicates[p]) == 1]
    if obj is not None:
        for partner in partners:
            if partner == obj:
                continue
            for rel in relations:
                add(_typed_atom(domain, rel, (obj, partner)))
        for pred in sensed[:1]:  # the room: holding of the object first, as the paper asks
            add(_typed_atom(domain, pred, (obj,)))
    for pred in sensed[1:]:
        for o in objs:
            add(_typed_atom(domain, pred, (o,)))
    return tuple(out)
