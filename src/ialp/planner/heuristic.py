"""A classical goal-distance estimate (h_add, the additive delete-relaxation heuristic).

Used as the goal-progress term of the SayCan-style combined score. It is computed on ialp's
grounded semantics: conditional effects count when their condition is relaxed-reachable.
"""

from __future__ import annotations

import math

from ialp.pddl.logic import And, Atom, Formula, Not, Or
from ialp.pddl.model import State
from ialp.pddl.semantics import Semantics

__all__ = ["h_add"]


def _cost(f: Formula, costs: dict[Atom, float], state: State) -> float:
    if isinstance(f, Atom):
        return costs.get(f, math.inf)
    if isinstance(f, Not):
        # relaxed: a negative literal costs nothing if true now, else treat as reachable at 1
        return 0.0 if isinstance(f.arg, Atom) and f.arg not in state.atoms else 1.0
    if isinstance(f, And):
        return sum(_cost(a, costs, state) for a in f.args)
    if isinstance(f, Or):
        return min((_cost(a, costs, state) for a in f.args), default=math.inf)
    return 0.0


def h_add(sem: Semantics, state: State, goal: Formula, *, max_rounds: int = 64) -> float:
    """Additive relaxed cost of ``goal`` from ``state`` (``inf`` if relaxed-unreachable)."""
    costs: dict[Atom, float] = {a: 0.0 for a in state.atoms}
    infos = [sem.info(a) for a in sem.ground_actions]
    for _ in range(max_rounds):
        changed = False
        for info in infos:
            c = _cost(info.precondition, costs, state)
            if c == math.inf:
                continue
            for eff in info.effects:
                if not eff.literal.positive:
                    continue
                total = 1.0 + c + (_cost(eff.cond, costs, state) if eff.cond != And(()) else 0.0)
                atom = eff.literal.atom
                if total < costs.get(atom, math.inf):
                    costs[atom] = total
                    changed = True
        if not changed:
            break
    return _cost(goal, costs, state)
