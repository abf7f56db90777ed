"""The planning context: what one decision is made from — the augmented problem.

The augmentation builds it from observations; the planner decides from it. It holds the
robot's belief (never the world's truth): the current state, the goal, the task objects, the
instruction and the last action, plus what the episode's history forbids.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from ialp.pddl.logic import Atom, Formula
from ialp.pddl.model import Domain, GroundAction, State, TypedObject
from ialp.pddl.writer import write_problem

__all__ = ["PlanningContext"]


@dataclass(frozen=True)
class PlanningContext:
    """What one decision is made from (the planner's belief, never the world's truth)."""

    instruction: str
    domain: Domain
    objects: tuple[TypedObject, ...]
    state: State
    goal: Formula
    last: str = ""
    blocked: frozenset[GroundAction] = frozenset()  # failed repeatedly: the gate refuses them
    revisits: frozenset[GroundAction] = frozenset()  # done before from this state: a cycle
    #: the confidence of each atom's fact where it is below 1 (perception scores, model
    #: probabilities); scores that use feasibility multiply them in
    confidence: Mapping[Atom, float] = field(default_factory=dict)

    def problem_text(self, hidden: frozenset[str] = frozenset()) -> str:
        state = self.state.without(hidden) if hidden else self.state
        return write_problem(self.domain, self.objects, state, self.goal, name="current")
