"""``ialp augment TASK``: the first step's augmented problem, without running the episode.

The debugging view for a goal that comes out wrong: the objects the instruction names and
what they matched, how the instruction was read (clauses, requests, statements), the goal with
its alternatives and the readings left out, every fact with its source, and the PDDL problem.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import replace
from typing import Any

from rich.console import Console
from rich.table import Table

from ialp.cli_loop import (
    add_llm_options,
    add_planner_options,
    add_world_options,
    make_llm,
    make_vlm,
    settings_from,
)
from ialp.errors import ConfigError

__all__ = ["cmd_augment", "register"]


def _task(args: argparse.Namespace) -> Any:
    from ialp.tasks import get_task

    task = get_task(args.task)
    if args.instruction is not None:
        if not args.instruction.strip():
            raise ConfigError("--instruction is empty: say what the robot should do")
        task = replace(task, instruction=args.instruction)
    return task


def cmd_augment(args: argparse.Namespace, out: Console) -> int:
    from ialp.augment import Augmenter
    from ialp.pddl.writer import write_problem
    from ialp.world import WORLDS

    task = _task(args)
    settings = settings_from(args)
    world = WORLDS.make(settings.world, **settings.world_options)
    with out.status("loading the LLM..."):
        backend = make_llm(args)
        vlm = make_vlm(args)
    try:
        obs = world.reset(task, seed=args.seed)
        aug = Augmenter(backend, task.domain, settings.augment, vlm=vlm)
        aug.reset(task.instruction, obs)
        built = aug.build(obs)
    finally:
        for b in (backend, vlm):
            if b is not None:
                b.close()
        world.close()
    record = built.record
    if args.json:
        out.print_json(
            json.dumps(
                {
                    "instruction": task.instruction,
                    "record": record,
                    "facts": [f.to_dict() for f in built.facts],
                    "goal_error": built.goal_error,
                },
                default=str,
            )
        )
        return 0 if built.context is not None else 1
    out.print(f"[bold]instruction[/bold]: {task.instruction}", markup=True, highlight=False)
    out.print(f"world: {world.name}    goal method: {settings.augment.goal}")
    setup = record.get("setup", {})
    _objects(setup, record, out)
    reading = (record.get("goal_reading") or {}).get("reading")
    if reading:
        _reading(reading, out)
    _goal(record, built, out)
    _facts(built.facts, out)
    if built.context is not None:
        ctx = built.context
        out.print("[bold]problem[/bold]")
        out.print(
            write_problem(task.domain, ctx.objects, ctx.state, ctx.goal),
            markup=False,
            highlight=False,
        )
    return 0 if built.context is not None else 1


def _objects(setup: dict[str, Any], record: dict[str, Any], out: Console) -> None:
    table = Table(title="objects the instruction names", title_justify="left")
    for col in ("said", "matched", "score", "runner-up", "how"):
        table.add_column(col, overflow="fold")
    for m in setup.get("matches", []):
        runner = m.get("runner_up")
        rs = m.get("runner_up_score")
        table.add_row(
            str(m.get("query")),
            str(m.get("object") or "-"),
            f"{m.get('score', 0):.2f}",
            f"{runner} {rs:.2f}" if runner and rs is not None else "-",
            f"LLM extraction, {m.get('method')}",
        )
    reading = (record.get("goal_reading") or {}).get("reading") or {}
    for m in reading.get("mentions", []):
        table.add_row(
            m["text"], str(m["object"] or "- (unknown)"), f"{m['score']:.2f}", "-", m["how"]
        )
    out.print(table)


def _reading(reading: dict[str, Any], out: Console) -> None:
    out.print("[bold]reading[/bold]")
    for i, c in enumerate(reading.get("clauses", [])):
        out.print(f"  clause {i}: {c}", markup=False)
    for r in reading.get("requests", []):
        binding = ", ".join(f"{k}={v}" for k, v in r["binding"].items())
        out.print(
            f"  asks   (clause {r['clause']}): {r['phrase']}  [{binding}]  -> "
            + (" | ".join(r["readings"]) or f"unknown: {', '.join(r['unknown'])}")
            + f"  quality {r['quality']:.2f}",
            markup=False,
        )
    for s in reading.get("statements", []):
        out.print(
            f"  states (clause {s['clause']}): {s['phrase']}  -> {' | '.join(s['readings'])}",
            markup=False,
        )


def _goal(record: dict[str, Any], built: Any, out: Console) -> None:
    gr = record.get("goal_reading")
    sel = record.get("goal_selection")
    if built.context is None:
        out.print(f"[red]no goal[/red]: {built.goal_error}", highlight=False)
    else:
        out.print(f"[bold]goal[/bold]: {record.get('goal')}", highlight=False)
    if gr:
        for c in gr.get("candidates", [])[:8]:
            out.print(f"  {c['score']:6.2f}  {c['text']}", markup=False)
        for r in gr.get("rejected", []):
            out.print(f"  left out: {r['text']} ({r['why']})", markup=False)
        if record.get("goal_fallback"):
            out.print(f"  fallback: {record['goal_fallback']}", markup=False)
    if sel:
        for c in sel.get("candidates", [])[:8]:
            out.print(f"  {c['rank_by']:7.2f}  {c['text']}  {c.get('english', '')}", markup=False)


def _facts(facts: Any, out: Console) -> None:
    table = Table(title="facts (the :init of the problem)", title_justify="left")
    for col in ("atom", "value", "source", "confidence", "evidence"):
        table.add_column(col, overflow="fold")
    for f in facts:
        ev = {k: v for k, v in f.evidence.items() if k not in ("logprobs", "p", "pair")}
        text = ", ".join(f"{k}: {v}" for k, v in list(ev.items())[:3])
        table.add_row(
            str(f.atom), "true" if f.value else "false", f.source, f"{f.confidence:.2f}", text[:80]
        )
    out.print(table)


def register(sub: Any) -> None:
    s = sub.add_parser(
        "augment",
        help="print the first step's augmented problem (objects, reading, goal, facts)",
    )
    s.add_argument("task", help="task name (see `ialp tasks`) or a task .toml file")
    s.add_argument("--instruction", help="another instruction for the task's scene")
    add_world_options(s, default="symbolic", example="noise=true")
    s.add_argument("--skill-failure", type=float, help=argparse.SUPPRESS)
    s.add_argument("--percept-noise", type=float, help=argparse.SUPPRESS)
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--json", action="store_true", help="the record as JSON")
    add_llm_options(s)
    add_planner_options(s)
    s.set_defaults(func=cmd_augment)
