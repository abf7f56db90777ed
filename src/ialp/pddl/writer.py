"""Writing PDDL problems: the current state as ``:init`` (the IALP convention) and a goal."""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from ialp.pddl.logic import TRUE, Formula, to_pddl
from ialp.pddl.model import Domain, State, TypedObject

__all__ = ["write_objects", "write_problem"]


def write_objects(objects: Iterable[TypedObject], indent: str = "        ") -> list[str]:
    by_type: dict[str, list[str]] = {}
    for o in sorted(objects):
        by_type.setdefault(o.type, []).append(o.name)
    # untyped names last: an untyped name before a typed list would take that list's type
    order = sorted(by_type, key=lambda t: (t == "object", t))
    return [f"{indent}{' '.join(by_type[t])}" + ("" if t == "object" else f" - {t}") for t in order]


def write_problem(
    domain: Domain,
    objects: Sequence[TypedObject],
    state: State,
    goal: Formula = TRUE,
    *,
    name: str = "task",
    comment: str = "",
) -> str:
    """PDDL problem text whose ``:init`` is ``state`` (sorted, so the text is stable)."""
    lines = []
    if comment:
        lines.extend(f"; {c}" for c in comment.splitlines())
    lines.append(f"(define (problem {name})")
    lines.append(f"    (:domain {domain.name})")
    lines.append("    (:objects")
    lines.extend(write_objects(objects))
    lines.append("    )")
    lines.append("    (:init")
    lines.extend(f"        {a}" for a in state.to_pddl())
    lines.append("    )")
    lines.append(f"    (:goal {to_pddl(goal)})")
    lines.append(")")
    return "\n".join(lines) + "\n"


def write_domain(domain: Domain, *, actions: Sequence[str] | None = None) -> str:
    """PDDL text of ``domain`` as ialp understands it (optionally only some actions)."""
    from ialp.pddl.model import ROOT_TYPE

    names = list(domain.actions) if actions is None else list(actions)
    lines = [f"(define (domain {domain.name})"]
    if domain.requirements:
        lines.append(f"    (:requirements {' '.join(domain.requirements)})")
    if domain.types:
        by_parent: dict[str, list[str]] = {}
        for t, parent in domain.types.items():
            by_parent.setdefault(parent, []).append(t)
        lines.append("    (:types")
        # names without a parent must come last, or they would take the next list's type
        for parent in sorted(by_parent, key=lambda t: (t == ROOT_TYPE, t)):
            kids = " ".join(sorted(by_parent[parent]))
            lines.append(f"        {kids} - {parent}" if parent != ROOT_TYPE else f"        {kids}")
        lines.append("    )")
    if domain.constants:
        lines.append("    (:constants")
        lines.extend(write_objects(domain.constants))
        lines.append("    )")
    lines.append("    (:predicates")
    for name, params in domain.predicates.items():
        lines.append(f"        ({' '.join([name, *(str(p) for p in params)])})")
    lines.append("    )")
    for n in names:
        lines.append("    " + domain.actions[n].to_pddl().replace("\n", "\n    "))
    lines.append(")")
    return "\n".join(lines) + "\n"
