"""In-context worked examples made by the oracle from other tasks' states.

For a task T, examples come only from the *other* tasks: their reference trajectories are
replayed, and at chosen steps the oracle's optimal next action is the example's answer. The
evaluated state never appears among the examples.
"""

from __future__ import annotations

from collections.abc import Sequence

from ialp.pddl.oracle import Oracle
from ialp.pddl.semantics import semantics_for
from ialp.pddl.writer import write_problem
from ialp.planner.prompts import WorkedExample
from ialp.tasks import Task, iter_tasks

__all__ = ["worked_examples"]


def worked_examples(
    exclude: str, n: int, *, tasks: Sequence[Task] | None = None
) -> tuple[WorkedExample, ...]:
    """``n`` examples from tasks other than ``exclude`` (a task name or an instruction), at
    varied steps of their plans."""
    if n <= 0:
        return ()
    pool = [t for t in (tasks or iter_tasks()) if exclude not in (t.name, t.instruction)]
    out: list[WorkedExample] = []
    for i, task in enumerate(pool):
        if len(out) >= n:
            break
        objects = task.relevant_objects()
        sem = semantics_for(task.domain, tuple(sorted(set(task.objects))))
        state = task.init
        plan = [a for a in task.reference_plan if a.name != "stop"]
        stop_at = (2 * i + 1) % max(1, len(plan))  # a different step for each task
        for a in plan[:stop_at]:
            state = sem.apply(state, a)
        names = {o.name for o in objects}
        shown = state.restrict(task.domain.predicates)
        shown = type(state).of(a for a in shown.atoms if set(a.args) <= names)
        oracle = Oracle(task.domain, objects)
        nxt = oracle.optimal_next_actions(shown, task.goal)
        if not nxt.actions:
            continue
        action = sorted(nxt.actions)[0]
        problem = write_problem(task.domain, objects, shown, task.goal, name=f"{task.name}_step")
        out.append(WorkedExample(task.instruction, problem, str(action)))
    return tuple(out)
