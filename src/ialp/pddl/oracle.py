"""The oracle: optimal classical plans and the set of optimal next actions from any state.

Two engines, one answer (both are exact for unit-cost actions, and the tests check that they
agree on every built-in task and on standard planning domains):

* ``bfs`` (the default) — breadth-first search over ialp's own grounded semantics, in memory.
  It yields all first actions of all optimal plans in one search, which is what judging a
  planner needs, and answers a room-task query in ~0.1 s against ~0.7 s (plan) and ~10 s
  (next actions) for Fast Downward. Among equally short plans it prefers actions on the
  goal's objects, so the plan it prints is the one a person would write.
* ``fast-downward`` — Fast Downward (``astar(blind())``, optimal, supports conditional effects)
  through unified-planning. About 0.2 s per call, nearly all of it process start.

``ialp bench oracle`` measures both.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Sequence
from dataclasses import dataclass

from ialp.errors import PlannerError, UnknownNameError
from ialp.pddl.logic import Formula, atoms_of, holds
from ialp.pddl.model import Domain, GroundAction, State, TypedObject
from ialp.pddl.semantics import semantics_for
from ialp.pddl.writer import write_problem

__all__ = ["ENGINES", "NextActions", "Oracle", "Plan"]

log = logging.getLogger(__name__)

ENGINES = ("bfs", "fast-downward")


@dataclass(frozen=True)
class Plan:
    """An optimal plan (``stop``/``alert`` are not part of it)."""

    actions: tuple[GroundAction, ...]
    engine: str
    seconds: float
    expanded: int = 0

    def __len__(self) -> int:
        return len(self.actions)


@dataclass(frozen=True)
class NextActions:
    """The first actions of all optimal plans from a state.

    ``distance`` is the optimal plan length (0 when the goal already holds, then the only
    optimal next action is ``stop``); ``None`` means the goal is unreachable (``alert``).
    """

    actions: frozenset[GroundAction]
    distance: int | None
    seconds: float

    @property
    def solvable(self) -> bool:
        return self.distance is not None


STOP = GroundAction("stop")
ALERT = GroundAction("alert")


class Oracle:
    """Optimal planning over ``domain`` and ``objects``."""

    def __init__(
        self,
        domain: Domain,
        objects: Sequence[TypedObject],
        *,
        engine: str = "bfs",
        max_states: int = 500_000,
    ):
        if engine not in ENGINES:
            raise UnknownNameError("oracle engine", engine, ENGINES)
        self.domain = domain
        self.objects = tuple(sorted(set(objects)))
        self.engine = engine
        self.max_states = max_states
        self.semantics = semantics_for(domain, self.objects)
        self._cache: dict[tuple[State, Formula], NextActions] = {}

    # --- public API ---
    def plan(self, state: State, goal: Formula) -> Plan | None:
        """An optimal plan from ``state`` to ``goal``, or ``None`` if there is none."""
        t0 = time.perf_counter()
        if self.engine == "fast-downward":
            acts = _fast_downward(self.domain, self.objects, state, goal)
            return None if acts is None else Plan(acts, self.engine, time.perf_counter() - t0)
        res = self._bfs(state, goal, all_first=False)
        if res is None:
            return None
        return Plan(res[0], self.engine, time.perf_counter() - t0, res[2])

    def distance(self, state: State, goal: Formula) -> int | None:
        p = self.plan(state, goal)
        return None if p is None else len(p)

    def optimal_next_actions(self, state: State, goal: Formula) -> NextActions:
        """All first actions of optimal plans ({stop} at the goal, {alert} if unsolvable)."""
        key = (state, goal)
        if key in self._cache:
            return self._cache[key]
        t0 = time.perf_counter()
        if holds(goal, state.atoms):
            out = NextActions(frozenset({STOP}), 0, time.perf_counter() - t0)
        elif self.engine == "bfs":
            res = self._bfs(state, goal, all_first=True)
            if res is None:
                out = NextActions(frozenset({ALERT}), None, time.perf_counter() - t0)
            else:
                out = NextActions(frozenset(res[1]), len(res[0]), time.perf_counter() - t0)
        else:
            out = self._next_by_replanning(state, goal, t0)
        self._cache[key] = out
        return out

    # --- engines ---
    def _next_by_replanning(self, state: State, goal: Formula, t0: float) -> NextActions:
        d = self.distance(state, goal)
        if d is None:
            return NextActions(frozenset({ALERT}), None, time.perf_counter() - t0)
        best = set()
        for a, nxt in self.semantics.successors(state):
            dn = 0 if holds(goal, nxt.atoms) else self.distance(nxt, goal)
            if dn is not None and dn == d - 1:
                best.add(a)
        return NextActions(frozenset(best), d, time.perf_counter() - t0)

    def _bfs(
        self, start: State, goal: Formula, *, all_first: bool
    ) -> tuple[tuple[GroundAction, ...], set[GroundAction], int] | None:
        """Layered BFS. Returns (one optimal plan, all optimal first actions, states seen)."""
        sem = self.semantics
        if holds(goal, start.atoms):
            return (), set(), 1
        # Among optimal plans, the first one found prefers actions on the goal's objects
        # (``(move book)`` rather than ``(move black_table)`` when the book is the goal).
        goal_objects = {arg for atom in atoms_of(goal) for arg in atom.args}

        def order(pair: tuple[GroundAction, State]) -> bool:
            return not any(arg in goal_objects for arg in pair[0].args)

        depth = {start: 0}
        parents: dict[State, list[tuple[State, GroundAction]]] = {start: []}
        frontier = [start]
        d = 0
        while frontier:
            d += 1
            nxt_frontier: list[State] = []
            goals: list[State] = []
            for s in frontier:
                for a, s2 in sorted(sem.successors(s), key=order):
                    seen = depth.get(s2)
                    if seen is None:
                        depth[s2] = d
                        parents[s2] = [(s, a)]
                        nxt_frontier.append(s2)
                        if holds(goal, s2.atoms):
                            goals.append(s2)
                    elif seen == d and all_first:
                        parents[s2].append((s, a))
                if len(depth) > self.max_states:
                    raise PlannerError(
                        f"the oracle gave up after {self.max_states} states (raise max_states "
                        "or use engine='fast-downward')"
                    )
            if goals:
                return (*self._extract(start, goals, parents, depth, all_first), len(depth))
            frontier = nxt_frontier
        return None

    @staticmethod
    def _extract(start, goals, parents, depth, all_first):
        # one plan
        plan: list[GroundAction] = []
        s = goals[0]
        while s != start:
            prev, a = parents[s][0]
            plan.append(a)
            s = prev
        plan.reverse()
        if not all_first:
            return tuple(plan), set()
        # all optimal first actions: walk back from every goal state along all shortest edges
        first: set[GroundAction] = set()
        layer = set(goals)
        while layer:
            prev_layer = set()
            for s in layer:
                for p, a in parents[s]:
                    if p == start:
                        first.add(a)
                    elif depth[p] == depth[s] - 1:
                        prev_layer.add(p)
            layer = prev_layer
        return tuple(plan), first


# --- Fast Downward through unified-planning ------------------------------------------------

_FD_SEARCH = "astar(blind())"


def _fast_downward(
    domain: Domain, objects: Sequence[TypedObject], state: State, goal: Formula
) -> tuple[GroundAction, ...] | None:
    try:
        import unified_planning.shortcuts as ups
        from unified_planning.engines import PlanGenerationResultStatus as S
        from unified_planning.io import PDDLReader
    except ImportError as e:  # pragma: no cover - a dependency of ialp
        raise PlannerError(
            f"unified-planning is not installed ({e}); "
            "pip install unified-planning up-fast-downward"
        ) from None
    domain_text = _domain_text(domain)
    problem_text = write_problem(domain, objects, state, goal, name="oracle")
    problem = PDDLReader().parse_problem_string(domain_text, problem_text)
    ups.get_environment().credits_stream = None
    try:
        with ups.OneshotPlanner(
            name="fast-downward", params={"fast_downward_search_config": _FD_SEARCH}
        ) as planner:
            result = planner.solve(problem)
    except Exception as e:  # engine missing or crashed: say which
        raise PlannerError(f"Fast Downward failed: {e}") from e
    if result.status in (S.UNSOLVABLE_PROVEN, S.UNSOLVABLE_INCOMPLETELY):
        return None
    if result.plan is None:
        raise PlannerError(f"Fast Downward returned no plan (status {result.status.name})")
    out = []
    for ai in result.plan.actions:
        out.append(
            GroundAction(
                ai.action.name.lower(), tuple(str(p).lower() for p in ai.actual_parameters)
            )
        )
    return tuple(out)


def _domain_text(domain: Domain) -> str:
    # Fast Downward's translator rejects actions without effects (unified-planning writes them
    # without an :effect field); such actions never appear in an optimal plan, so leave them out.
    from ialp.pddl.writer import write_domain

    keep = [n for n, a in domain.actions.items() if a.effects]
    return write_domain(domain, actions=keep)
