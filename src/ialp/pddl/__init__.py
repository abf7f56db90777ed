"""PDDL: the symbolic core of ialp (one home per type), a parser, a writer and the oracle."""

from __future__ import annotations

from functools import lru_cache
from importlib import resources

from ialp.pddl.logic import (
    FALSE,
    TRUE,
    And,
    Atom,
    Equals,
    Exists,
    Forall,
    Formula,
    Imply,
    Not,
    Or,
    Param,
    holds,
    to_pddl,
)
from ialp.pddl.model import ActionSchema, Domain, GroundAction, Problem, State, TypedObject
from ialp.pddl.parser import load_domain, load_problem, parse_domain, parse_formula, parse_problem
from ialp.pddl.semantics import Check, Semantics, semantics_for
from ialp.pddl.text import parse_action, parse_goal
from ialp.pddl.writer import write_problem

__all__ = [
    "FALSE",
    "TRUE",
    "ActionSchema",
    "And",
    "Atom",
    "Check",
    "Domain",
    "Equals",
    "Exists",
    "Forall",
    "Formula",
    "GroundAction",
    "Imply",
    "Not",
    "Or",
    "Param",
    "Problem",
    "Semantics",
    "State",
    "TypedObject",
    "domain_text",
    "holds",
    "load_domain",
    "load_problem",
    "parse_action",
    "parse_domain",
    "parse_formula",
    "parse_goal",
    "parse_problem",
    "room_domain",
    "semantics_for",
    "to_pddl",
    "write_problem",
]


def domain_text(name: str = "room") -> str:
    """Text of a domain shipped with ialp (``room``)."""
    from ialp.errors import UnknownNameError

    files = resources.files("ialp.pddl") / "domains"
    known = sorted(p.name[: -len(".pddl")] for p in files.iterdir() if p.name.endswith(".pddl"))
    if name not in known:
        raise UnknownNameError("built-in domain", name, known)
    return (files / f"{name}.pddl").read_text(encoding="utf-8")


@lru_cache(maxsize=8)
def room_domain(name: str = "room") -> Domain:
    """The room domain shipped with ialp (with its predicate roles), parsed once."""
    from ialp.pddl.roles import with_metadata

    domain = parse_domain(domain_text(name), source=f"ialp:{name}.pddl")
    roles = resources.files("ialp.pddl") / "domains" / f"{name}.roles.toml"
    if roles.is_file():
        text = roles.read_text(encoding="utf-8")
        domain = with_metadata(domain, text, source=f"ialp:{name}.roles.toml")
    return domain
