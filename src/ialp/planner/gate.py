"""The feasibility gate: a candidate is executed only if it can be executed.

It checks the candidate's preconditions in the current (believed) state, lets ``stop`` pass
only when the goal holds, and rejects an action whose effects all hold already (a no-op).
Each check is switchable and every verdict is recorded with its reason. The agent adds two
refusals from the episode's history: actions that failed in the world repeatedly
(``blocked``) and actions already taken successfully from this very believed state, which
would only go round the same cycle again (``revisits``).
"""

from __future__ import annotations

from dataclasses import dataclass

from ialp.pddl.logic import Formula, holds
from ialp.pddl.model import GroundAction, State
from ialp.pddl.semantics import Semantics

__all__ = ["FeasibilityGate", "Verdict"]

SPECIAL = ("stop", "alert")


@dataclass(frozen=True)
class Verdict:
    """``code`` is one of ``ok``, ``infeasible``, ``stop-before-goal``, ``no-op``,
    ``repeated-failure``, ``cycle``."""

    passed: bool
    code: str
    reason: str = ""


@dataclass(frozen=True)
class FeasibilityGate:
    semantics: Semantics
    check_preconditions: bool = True
    stop_needs_goal: bool = True
    reject_noop: bool = True

    def judge(
        self,
        state: State,
        goal: Formula,
        action: GroundAction,
        blocked: frozenset[GroundAction] = frozenset(),
        revisits: frozenset[GroundAction] = frozenset(),
    ) -> Verdict:
        if action.name == "alert":
            return Verdict(True, "ok", "alert is always allowed")
        if action in blocked:
            return Verdict(
                False, "repeated-failure", f"{action} failed in the world repeatedly; try another"
            )
        if action in revisits:
            return Verdict(
                False,
                "cycle",
                f"{action} was already done from this same state and the robot came back to "
                "it; doing it again repeats the loop, so try another",
            )
        if action.name == "stop":
            if self.stop_needs_goal and not holds(goal, state.atoms):
                return Verdict(False, "stop-before-goal", "the goal does not hold yet")
            return Verdict(True, "ok", "the goal holds" if self.stop_needs_goal else "")
        if self.check_preconditions:
            check = self.semantics.check(state, action)
            if not check.ok:
                return Verdict(False, "infeasible", check.reason())
        if self.reject_noop and not self.semantics.changes(state, action):
            return Verdict(False, "no-op", f"{action} would change nothing: its effects hold")
        return Verdict(True, "ok")

    def passing(
        self,
        state: State,
        goal: Formula,
        blocked: frozenset[GroundAction] = frozenset(),
        revisits: frozenset[GroundAction] = frozenset(),
    ) -> list[GroundAction]:
        """Every ground action the gate lets through in ``state`` (``alert`` last)."""
        out = [
            a
            for a in self.semantics.ground_actions
            if a.name not in SPECIAL and self.judge(state, goal, a, blocked, revisits).passed
        ]
        stop = GroundAction("stop")
        if self.judge(state, goal, stop).passed:
            out.append(stop)
        out.append(GroundAction("alert"))
        return out
