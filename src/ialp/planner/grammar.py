"""GBNF grammars that only admit well-formed actions over the known objects."""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from ialp.pddl.model import Domain, TypedObject

__all__ = ["action_grammar"]


def _lit(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def action_grammar(
    domain: Domain, objects: Sequence[TypedObject], *, actions: Iterable[str] | None = None
) -> str:
    """A grammar for ``(name arg ...)`` where each argument is an object of the right type."""
    pools = domain.objects_by_type(objects)
    rules: list[str] = []
    alts: list[str] = []
    type_rules: dict[str, str] = {}
    for name in actions or domain.actions:
        schema = domain.actions[name]
        parts = [_lit("(" + name)]
        ok = True
        for p in schema.params:
            names = pools.get(p.type, ())
            if not names:
                ok = False
                break
            rule = type_rules.setdefault(p.type, "t-" + p.type.replace("_", "-"))
            parts.append(_lit(" ") + " " + rule)
        if not ok:
            continue
        parts.append(_lit(")"))
        alts.append(" ".join(parts))
    rules.append("root ::= " + " | ".join(alts))
    for t, rule in sorted(type_rules.items()):
        rules.append(f"{rule} ::= " + " | ".join(_lit(n) for n in pools[t]))
    return "\n".join(rules) + "\n"
