"""One exception root for everything `ialp` raises on purpose.

Library code raises these; only the command line turns them into exit codes. Every message
names what was wrong and, where the set is known, what is accepted.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable

__all__ = [
    "ActionError",
    "BackendError",
    "BackendUnavailable",
    "ConfigError",
    "DomainError",
    "IalpError",
    "ParseError",
    "PlannerError",
    "TaskError",
    "UnknownNameError",
    "did_you_mean",
]


class IalpError(Exception):
    """Root of all errors raised by `ialp` for bad input or unavailable parts."""


class ConfigError(IalpError):
    """A configuration value (flag, file, environment variable) is invalid."""


class DomainError(IalpError):
    """A PDDL domain or problem is inconsistent (unknown type, predicate, arity...)."""


class ParseError(IalpError):
    """Text could not be parsed (PDDL, an action, a goal, a task file).

    ``source`` names where the text came from and ``line`` is 1-based when known.
    """

    def __init__(self, message: str, *, source: str | None = None, line: int | None = None):
        where = ""
        if source is not None:
            where = f"{source}:{line}: " if line is not None else f"{source}: "
        super().__init__(f"{where}{message}")
        self.source = source
        self.line = line
        self.reason = message


class ActionError(ParseError):
    """An action string does not denote a ground action of the domain."""


class TaskError(IalpError):
    """A task file is malformed."""


class UnknownNameError(IalpError, KeyError):
    """A name looked up in a registry or a domain does not exist."""

    def __init__(self, kind: str, name: str, known: Iterable[str]):
        self.kind = kind
        self.name = name
        self.known = sorted(known)
        super().__init__(f"unknown {kind} {name!r}{did_you_mean(name, self.known)}")

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0])


class BackendError(IalpError):
    """An LLM backend failed (endpoint unreachable after retries, bad answer...)."""


class BackendUnavailable(BackendError):
    """An LLM backend cannot be used here (a package or model is not installed)."""


class PlannerError(IalpError):
    """A planner could not answer (engine missing, malformed plan...)."""


def did_you_mean(name: str, known: Iterable[str], *, limit: int = 3) -> str:
    """Return ``"; did you mean 'x'?"`` or a list of what is accepted, for an error message."""
    known = sorted(set(known))
    if not known:
        return ""
    close = difflib.get_close_matches(name.lower(), [k.lower() for k in known], n=limit, cutoff=0.6)
    lowered = {k.lower(): k for k in known}
    if close:
        names = " or ".join(repr(lowered[c]) for c in close)
        return f"; did you mean {names}?"
    if len(known) <= 15:
        return f"; accepted: {', '.join(known)}"
    return f"; {len(known)} names are accepted, e.g. {', '.join(known[:8])}"
