"""Benchmark of the symbolic core: enumerating applicable actions and oracle queries."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from ialp.pddl.oracle import Oracle
from ialp.pddl.semantics import Semantics
from ialp.tasks import iter_tasks

__all__ = ["CoreBenchRow", "bench_core"]


@dataclass(frozen=True)
class CoreBenchRow:
    task: str
    ground_actions: int
    applicable: int
    enumerate_ms: float
    bfs_plan_ms: float
    bfs_next_ms: float
    fd_plan_ms: float | None
    fd_next_ms: float | None
    plan_length: int | None


def _median_ms(fn: Callable[[], object], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1000)
    return statistics.median(times)


def bench_core(
    tasks: Sequence[str] | None = None,
    *,
    fast_downward: bool = True,
    repeat: int = 200,
    progress: Callable[[str], None] | None = None,
) -> list[CoreBenchRow]:
    """Time enumeration of applicable actions and oracle queries on each task's initial state."""
    rows = []
    for task in iter_tasks(tasks):
        if progress:
            progress(task.name)
        sem = Semantics(task.domain, task.objects)
        enum_ms = _median_ms(lambda s=sem, t=task: s.applicable_actions(t.init), repeat)
        bfs = Oracle(task.domain, task.objects, engine="bfs")
        plan_ms = _median_ms(lambda o=bfs, t=task: o.plan(t.init, t.goal), 5)
        # a fresh oracle each time: the next-action set is cached per state
        next_ms = _median_ms(
            lambda t=task: Oracle(t.domain, t.objects).optimal_next_actions(t.init, t.goal), 5
        )
        plan = bfs.plan(task.init, task.goal)
        fd_plan = fd_next = None
        if fast_downward:
            fd = Oracle(task.domain, task.objects, engine="fast-downward")
            fd_plan = _median_ms(lambda o=fd, t=task: o.plan(t.init, t.goal), 3)
            fd_next = _median_ms(
                lambda t=task: Oracle(
                    t.domain, t.objects, engine="fast-downward"
                ).optimal_next_actions(t.init, t.goal),
                1,
            )
        rows.append(
            CoreBenchRow(
                task=task.name,
                ground_actions=len(sem.ground_actions),
                applicable=len(sem.applicable_actions(task.init)),
                enumerate_ms=enum_ms,
                bfs_plan_ms=plan_ms,
                bfs_next_ms=next_ms,
                fd_plan_ms=fd_plan,
                fd_next_ms=fd_next,
                plan_length=None if plan is None else len(plan),
            )
        )
    return rows
