"""``ialp run``'s compact step lines: a step in two lines that fit the terminal's width.

Line 1: the step, the chosen action, the outcome, LLM calls and seconds. Line 2: the top
candidates, best first, each with its score (summed token log-probability, or h_add for the
planners without an LLM) and the gate's verdict when it refused. Anything longer than the
width is cut with an ellipsis; ``ialp run --detail`` shows the full table instead.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

__all__ = ["LEGEND", "candidate_label", "step_lines"]

#: Printed once above the steps.
LEGEND = "step action outcome calls s / candidates: token log-prob or h=h_add, refusals"

_VERDICT = {
    "ok": "",
    "infeasible": "infeasible",
    "unparseable": "unparsed",
    "stop-before-goal": "early stop",
    "no-op": "no-op",
    "repeated-failure": "refailed",
    "cycle": "cycle",
}


def _cut(text: str, width: int) -> str:
    return text if len(text) <= width else text[: max(0, width - 1)] + "…"


def candidate_label(c: Any) -> str:
    """``(move book) -4.2`` (summed token log-probability) / ``(move book) h=3`` (h_add, no
    LLM) / ``(grasp cup) -9.1 infeasible`` (refused by the gate)."""
    name = str(c.action) if c.action is not None else " ".join(c.text.split())[:24]
    if c.origin == "null":
        h = c.components.get("h")
        score = f"h={h:g}" if h is not None else ""
    else:
        score = f"{c.logprob:.1f}" if math.isfinite(c.logprob) else "-inf"
    verdict = "" if c.passed else _VERDICT.get(c.verdict, c.verdict)
    return " ".join(x for x in (name, score, verdict) if x)


def _ranked(cands: Sequence[Any], chosen: str) -> list[Any]:
    """The chosen candidate first, then those that passed the gate by score, then the rest."""

    def key(c: Any) -> tuple[bool, bool, float]:
        score = c.score if c.score is not None else -1e9
        return (c.passed and str(c.action) == chosen, c.passed, score)

    return sorted(cands, key=key, reverse=True)


def step_lines(
    step: int, decision: Any, result: Any, *, width: int = 80, top: int = 3
) -> list[str]:
    """The two plain-text lines of a step (no markup), each at most ``width`` characters."""
    action = str(decision.action)
    if decision.action.name in ("stop", "alert"):
        outcome = decision.reason or decision.action.name
    else:
        outcome = "ok" if result.ok else f"FAILED {result.failure or result.reason}"
    tail = (
        f"{decision.llm_calls} call{'s' if decision.llm_calls != 1 else ''} {decision.seconds:.1f}s"
    )
    head = f"{step:>3} {action}  {outcome}"
    room = width - len(tail) - 1
    line1 = (_cut(head, room).ljust(room) + " " + tail) if room > 20 else _cut(head, width)
    cands = _ranked(decision.candidates, action)
    shown = ", ".join(candidate_label(c) for c in cands[:top])
    more = len(cands) - min(top, len(cands))
    refused = sum(not c.passed for c in cands)
    note = f" (+{more}; {refused} refused)" if more else ""
    line2 = "    " + (shown or "no candidates")
    if len(line2) + len(note) > width:
        line2 = _cut(line2, width - len(note))
    return [line1, line2 + note]
