"""Reading what an LLM writes: ground actions and goals, in the forms models actually produce.

Accepted action forms (any case, any spacing, an optional trailing period)::

    (grasp paper_box)    grasp(paper_box)    grasp paper_box    place(paper_box, black_table)

Anything else fails with an :class:`~ialp.errors.ActionError` that says what was wrong
(unknown action or object with "did you mean", wrong arity, wrong type) and what is accepted.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from ialp.errors import ActionError, ParseError, did_you_mean
from ialp.pddl.logic import TRUE, Formula, ground
from ialp.pddl.model import Domain, GroundAction, TypedObject
from ialp.pddl.parser import parse_formula

__all__ = ["parse_action", "parse_goal", "strip_wrappers"]

_NAME = re.compile(r"[a-z][a-z0-9_\-]*")
_MAX_LEN = 400
_FENCE = re.compile(r"^```[a-zA-Z]*\s*|\s*```$")


def strip_wrappers(text: str) -> str:
    """Remove markdown code fences and surrounding quotes/backticks an LLM may add."""
    t = text.strip()
    t = _FENCE.sub("", t).strip()
    while len(t) >= 2 and t[0] == t[-1] and t[0] in "`'\"":
        t = t[1:-1].strip()
    return t


def _split(text: str) -> list[str]:
    t = strip_wrappers(text)
    t = t.rstrip(".").strip()
    if not t:
        raise ActionError("empty action text; expected e.g. (grasp paper_box)")
    if t.startswith("("):
        if not t.endswith(")"):
            raise ActionError(
                f"unbalanced parentheses in {text!r}; expected e.g. (grasp paper_box)"
            )
        inner = t[1:-1]
        if "(" in inner or ")" in inner:
            raise ActionError(f"nested parentheses in {text!r}; expected e.g. (grasp paper_box)")
        return inner.replace(",", " ").split()
    m = re.fullmatch(r"([^\s(),]+)\s*\((.*)\)", t, flags=re.S)
    if m:
        head, inner = m.group(1), m.group(2)
        if "(" in inner or ")" in inner:
            raise ActionError(f"nested parentheses in {text!r}; expected e.g. grasp(paper_box)")
        args = [a.strip() for a in inner.split(",")] if inner.strip() else []
        if any(not a for a in args):
            raise ActionError(f"empty argument in {text!r}")
        out = [head]
        for a in args:
            out.extend(a.split())
        return out
    if "(" in t or ")" in t:
        raise ActionError(
            f"cannot read {text!r} as an action; accepted forms: (grasp paper_box), "
            "grasp(paper_box), grasp paper_box"
        )
    return t.replace(",", " ").split()


def parse_action(
    text: str, domain: Domain, objects: Sequence[TypedObject] | None = None
) -> GroundAction:
    """Parse ``text`` into a :class:`GroundAction` of ``domain`` over ``objects``.

    With ``objects=None`` only the action name and arity are checked.
    """
    if not isinstance(text, str):
        raise ActionError(f"action text must be a string, got {type(text).__name__}")
    if len(text) > _MAX_LEN:
        raise ActionError(f"action text is {len(text)} characters long (at most {_MAX_LEN})")
    parts = [p.lower() for p in _split(text)]
    if not parts:
        raise ActionError(f"empty action text {text!r}; expected e.g. (grasp paper_box)")
    name, args = parts[0], parts[1:]
    if not _NAME.fullmatch(name):
        raise ActionError(f"{name!r} is not an action name{did_you_mean(name, domain.actions)}")
    if name not in domain.actions:
        raise ActionError(f"unknown action {name!r}{did_you_mean(name, domain.actions)}")
    schema = domain.actions[name]
    if len(args) != schema.arity:
        raise ActionError(
            f"{name} takes {schema.arity} argument(s) {schema.signature()}, got {len(args)}"
            + (f": {' '.join(args)}" if args else "")
        )
    if objects is not None:
        types = {o.name: o.type for o in (*domain.constants, *objects)}
        for arg, p in zip(args, schema.params, strict=True):
            if arg not in types:
                raise ActionError(f"unknown object {arg!r}{did_you_mean(arg, types)}")
            if not domain.is_subtype(types[arg], p.type):
                fits = sorted(n for n, t in types.items() if domain.is_subtype(t, p.type))
                raise ActionError(
                    f"{name}: {arg} is a {types[arg]}, but {p.name} must be a {p.type}"
                    + (f" (e.g. {', '.join(fits[:6])})" if fits else "")
                )
    else:
        for arg in args:
            if not _NAME.fullmatch(arg):
                raise ActionError(f"{arg!r} is not an object name")
    return GroundAction(name, tuple(args))


_GOAL_LABEL = re.compile(r"^\s*(goal|the goal is)\s*:\s*", re.I)


def parse_goal(
    text: str, domain: Domain, objects: Sequence[TypedObject], *, source: str = "<goal>"
) -> Formula:
    """Parse a goal the way an LLM writes it and ground it over ``objects``.

    Accepts a single formula, ``(and ...)``/``(or ...)`` with ``not``, several atoms on separate
    lines (their conjunction), an optional ``(:goal ...)`` wrapper, code fences and a leading
    ``Goal:``. Predicates, arities, objects and types are checked against the domain.
    """
    t = _GOAL_LABEL.sub("", strip_wrappers(text))
    if not t.strip():
        raise ParseError("empty goal; expected e.g. (on paper_box black_table)", source=source)
    m = re.fullmatch(r"\s*\(\s*:goal\s+(.*)\)\s*", t, flags=re.S | re.I)
    if m:
        t = m.group(1)
    f = parse_formula(t, domain, objects, source=source)
    g = ground(f, {}, domain.objects_by_type(objects))
    if g == TRUE:
        raise ParseError(
            f"the goal {t.strip()!r} is empty (always true); expected e.g. "
            "(on paper_box black_table)",
            source=source,
        )
    return g
