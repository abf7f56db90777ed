"""Predicate roles: where the planner's side learns each predicate of a domain, declared once.

A domain file ``NAME.pddl`` may have a metadata file ``NAME.roles.toml`` beside it::

    # every predicate of the domain, with its role
    [predicates.find]
    role = "grounding"             # computed by perception
    mechanism = "voxel-map+a*"     # what computes it (goes into each fact's source)

    [predicates.holding]
    role = "sensed"                # the robot's own sensors (a VLM may answer it from images)
    mechanism = "gripper"

    [predicates.on]
    role = "promptable"            # answered by the LLM from the instruction and history
    gloss = "{0} is on {1}"        # an English reading, {0} {1} the arguments (optional)

Every consumer reads the roles from the :class:`~ialp.pddl.model.Domain`: the symbolic world
reports the grounding and sensed predicates, the augmentation answers the promptable ones,
and the ``no-feasibility`` ablation hides the grounding ones. A predicate the file does not
mention is promptable, and a domain without the file still runs (every predicate promptable,
with a warning): then nothing is perceived, so only what the LLM answers is known.
"""

from __future__ import annotations

import logging
import tomllib
from dataclasses import replace
from pathlib import Path

from ialp.errors import DomainError, did_you_mean
from ialp.pddl.model import ROLES, Domain, PredicateRole
from ialp.pddl.phrases import parse_phrases

__all__ = ["attach_roles", "parse_roles", "roles_path", "with_metadata"]

log = logging.getLogger(__name__)
_FIELDS = {"role", "mechanism", "gloss"}


def roles_path(domain_path: str | Path) -> Path:
    """``room.pddl`` -> ``room.roles.toml`` beside it."""
    p = Path(domain_path)
    return p.with_name(p.stem + ".roles.toml")


def parse_roles(text: str, domain: Domain, *, source: str = "<roles>") -> dict[str, PredicateRole]:
    """Read a roles file's text for ``domain``; errors name the file, field and what is
    accepted."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise DomainError(f"{source}: not valid TOML ({e})") from None
    extra = set(data) - {"predicates", "phrase"}
    if extra:
        raise DomainError(
            f"{source}: unknown section(s) {', '.join(sorted(extra))}; accepted: predicates, phrase"
        )
    table = data.get("predicates", {})
    if not isinstance(table, dict):
        raise DomainError(f"{source}: 'predicates' must be a table of predicate tables")
    out: dict[str, PredicateRole] = {}
    for name, entry in table.items():
        where = f"{source}: predicates.{name}"
        if name not in domain.predicates:
            raise DomainError(
                f"{where}: the domain {domain.name} has no predicate {name!r}"
                + did_you_mean(name, domain.predicates)
            )
        if not isinstance(entry, dict):
            raise DomainError(f"{where}: must be a table with role, mechanism, gloss")
        unknown = set(entry) - _FIELDS
        if unknown:
            raise DomainError(
                f"{where}: unknown field(s) {', '.join(sorted(unknown))}; accepted: "
                + ", ".join(sorted(_FIELDS))
            )
        role = entry.get("role")
        if role not in ROLES:
            raise DomainError(f"{where}: role {role!r}; accepted: {', '.join(ROLES)}")
        mechanism = entry.get("mechanism", "")
        gloss = entry.get("gloss", "")
        for key, value in (("mechanism", mechanism), ("gloss", gloss)):
            if not isinstance(value, str):
                raise DomainError(f"{where}: {key} must be a string")
        if role in ("grounding", "sensed") and not mechanism:
            mechanism = name
        arity = len(domain.predicates[name])
        for i in range(arity, arity + 3):
            if "{" + str(i) + "}" in gloss:
                raise DomainError(f"{where}: gloss uses {{{i}}} but {name} has {arity} argument(s)")
        out[name] = PredicateRole(name, role, mechanism, gloss)
    return out


def attach_roles(domain: Domain, path: str | Path | None) -> Domain:
    """``domain`` with the roles of the file at ``path`` (missing file: none, with a warning
    that every predicate is promptable)."""
    if path is None or not Path(path).is_file():
        log.warning(
            "domain %s has no roles file%s: every predicate is promptable (answered by the "
            "LLM) and nothing is perceived; see ialp.pddl.roles for the format",
            domain.name,
            f" ({path})" if path else "",
        )
        return domain
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as e:
        raise DomainError(f"cannot read roles file {p}: {e.strerror or e}") from None
    return with_metadata(domain, text, source=str(p))


def with_metadata(domain: Domain, text: str, *, source: str = "<roles>") -> Domain:
    """``domain`` with the roles and phrases of a metadata file's ``text``."""
    roles = parse_roles(text, domain, source=source)
    phrases = parse_phrases(
        tomllib.loads(text).get("phrase", []),
        {name: len(params) for name, params in domain.predicates.items()},
        source=source,
    )
    return replace(domain, roles=roles, phrases=phrases)
