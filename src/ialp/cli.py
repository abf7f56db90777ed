"""The ``ialp`` command line. The only place where errors become exit codes."""

from __future__ import annotations

import argparse
import logging
import sys
from collections.abc import Sequence
from pathlib import Path

from rich.console import Console
from rich.table import Table

from ialp import __version__
from ialp.errors import IalpError

log = logging.getLogger("ialp")

EXIT_USAGE = 2
EXIT_FAILED = 1


def _console() -> Console:
    return Console(highlight=False, soft_wrap=False)


# --- tasks / domain / plan -----------------------------------------------------------------


def cmd_tasks(args: argparse.Namespace, out: Console) -> int:
    from ialp.tasks import TASKS, get_task

    table = Table(title="Tasks", show_lines=False)
    for col in ("name", "title", "instruction", "objects", "goal"):
        table.add_column(col, overflow="fold")
    for spec in TASKS:
        t = get_task(spec.name)
        table.add_row(t.name, t.title, t.instruction, str(len(t.objects)), str(t.goal))
    out.print(table)
    return 0


def cmd_domain(args: argparse.Namespace, out: Console) -> int:
    from ialp.pddl import domain_text, load_domain

    if args.check:
        domain = load_domain(args.check)
        _check_independently(Path(args.check).read_text(encoding="utf-8"), str(args.check))
        out.print(
            f"[green]ok[/green] {args.check}: domain {domain.name}, {len(domain.types)} types, "
            f"{len(domain.predicates)} predicates, {len(domain.actions)} actions "
            "(accepted by ialp's parser and by unified-planning's PDDL reader)"
        )
        return 0
    if args.name.endswith(".pddl"):
        out.print(Path(args.name).read_text(encoding="utf-8"), markup=False)
    else:
        out.print(domain_text(args.name), markup=False)
    return 0


def _check_independently(text: str, source: str) -> None:
    """Parse the domain with unified-planning too (an independent reader)."""
    try:
        from unified_planning.io import PDDLReader
    except ImportError:  # pragma: no cover - a dependency
        log.warning("unified-planning is not installed: skipped the independent check")
        return
    try:
        PDDLReader().parse_problem_string(text)
    except Exception as e:
        raise IalpError(f"{source}: unified-planning's PDDL reader rejects it: {e}") from None


def cmd_plan(args: argparse.Namespace, out: Console) -> int:
    from ialp.pddl import Semantics, holds
    from ialp.pddl.oracle import Oracle
    from ialp.tasks import get_task

    task = get_task(args.task)
    sem = Semantics(task.domain, task.objects)
    oracle = Oracle(task.domain, task.objects, engine=args.engine)
    plan = oracle.plan(task.init, task.goal)
    out.print(f"[bold]{task.title}[/bold]: {task.instruction}")
    out.print(f"goal: {task.goal}    engine: {args.engine}")
    if plan is None:
        out.print("[red]unsolvable[/red]: no plan reaches the goal from the initial state")
        return EXIT_FAILED
    table = Table(show_lines=False)
    table.add_column("step", justify="right")
    table.add_column("action")
    table.add_column("check")
    table.add_column("changes", overflow="fold")
    state = task.init
    for i, action in enumerate(plan.actions, 1):
        check = sem.check(state, action)
        nxt = sem.apply(state, action)
        added = sorted(nxt.atoms - state.atoms)
        removed = sorted(state.atoms - nxt.atoms)
        change = " ".join([*(f"+{a}" for a in added), *(f"-{a}" for a in removed)])
        verdict = "[green]applicable[/green]" if check.ok else f"[red]{check.reason()}[/red]"
        table.add_row(str(i), str(action), verdict, change)
        state = nxt
    reached = holds(task.goal, state.atoms)
    table.add_row(
        str(len(plan.actions) + 1),
        "(stop)",
        "[green]goal holds[/green]" if reached else "[red]goal does not hold[/red]",
        "",
    )
    out.print(table)
    out.print(f"{len(plan.actions)} actions + stop, optimal; found in {plan.seconds * 1000:.1f} ms")
    return 0 if reached else EXIT_FAILED


# --- bench ---------------------------------------------------------------------------------


def cmd_bench_core(args: argparse.Namespace, out: Console) -> int:
    from ialp.bench.core import bench_core

    with out.status("timing the symbolic core and the oracle...") as status:
        rows = bench_core(
            args.tasks or None,
            fast_downward=not args.no_fast_downward,
            progress=lambda name: status.update(f"timing {name}..."),
        )
    table = Table(title="Symbolic core and oracle (median times, initial state of each task)")
    for col in (
        "task",
        "ground actions",
        "applicable",
        "enumerate applicable (ms)",
        "bfs plan (ms)",
        "bfs next actions (ms)",
        "fast-downward plan (ms)",
        "fast-downward next actions (ms)",
        "plan length",
    ):
        table.add_column(col, justify="right")

    def f(x: float | None) -> str:
        return "-" if x is None else f"{x:.3f}" if x < 10 else f"{x:.0f}"

    for r in rows:
        table.add_row(
            r.task,
            str(r.ground_actions),
            str(r.applicable),
            f(r.enumerate_ms),
            f(r.bfs_plan_ms),
            f(r.bfs_next_ms),
            f(r.fd_plan_ms),
            f(r.fd_next_ms),
            str(r.plan_length),
        )
    out.print(table)
    worst = max(r.enumerate_ms for r in rows)
    out.print(
        f"enumerating applicable actions: worst median {worst:.3f} ms "
        f"(target <= 1 ms: {'met' if worst <= 1 else 'NOT met'})"
    )
    return 0


# --- parser --------------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="ialp",
        description="Instruction-Augmented Long-Horizon Planning for mobile manipulation.",
    )
    p.add_argument("--version", action="version", version=f"ialp {__version__}")
    p.add_argument("-v", "--verbose", action="count", default=0, help="more log output")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")

    s = sub.add_parser("tasks", help="list the tasks")
    s.set_defaults(func=cmd_tasks)

    s = sub.add_parser("domain", help="print a domain, or validate a domain file")
    s.add_argument("name", nargs="?", default="room", help="built-in domain name or .pddl file")
    s.add_argument("--check", metavar="FILE", help="validate FILE and exit")
    s.set_defaults(func=cmd_domain)

    s = sub.add_parser("plan", help="the oracle's optimal plan for a task, step by step")
    s.add_argument("task", help="task name (see `ialp tasks`) or a task .toml file")
    s.add_argument(
        "--engine",
        choices=["bfs", "fast-downward"],
        default="bfs",
        help="oracle engine: ialp's exact breadth-first search (default) or Fast Downward",
    )
    s.set_defaults(func=cmd_plan)

    bench = sub.add_parser("bench", help="benchmarks that print figures")
    bsub = bench.add_subparsers(dest="bench", metavar="BENCH")
    b = bsub.add_parser("core", help="applicable-action enumeration and oracle query times")
    b.add_argument("--tasks", nargs="*", help="task names (default: all)")
    b.add_argument("--no-fast-downward", action="store_true", help="time only the bfs engine")
    b.set_defaults(func=cmd_bench_core)
    _add_extensions(sub, bsub)
    return p


def _add_extensions(sub: argparse._SubParsersAction, bsub: argparse._SubParsersAction) -> None:
    """Commands of the LLM layer and the closed loop (kept apart: they import more)."""
    from ialp import cli_augment, cli_loop, cli_sim, cli_view

    cli_loop.register(sub, bsub)
    cli_augment.register(sub)
    cli_sim.register(sub, bsub)
    cli_view.register(sub, bsub)


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=logging.WARNING - 10 * min(args.verbose, 2),
        format="%(levelname)s %(name)s: %(message)s",
    )
    if not getattr(args, "func", None):
        parser.print_help()
        return EXIT_USAGE
    out = _console()
    try:
        return int(args.func(args, out) or 0)
    except IalpError as e:
        Console(stderr=True, highlight=False).print(f"[red]error:[/red] {e}", markup=True)
        return EXIT_USAGE
    except KeyboardInterrupt:
        Console(stderr=True).print("interrupted")
        return 130


if __name__ == "__main__":
    sys.exit(main())
