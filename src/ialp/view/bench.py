"""``ialp bench view``: how fast a long trace and a large run open.

The inputs are synthetic and labelled so: a trace of N steps shaped like the room's (14
objects, ~40 facts with sources and evidence, K candidates with their tokens, the PDDL
problem), and a run folder of M episodes (``episodes.jsonl`` plus one short trace each),
written with :class:`ialp.trace.TraceWriter` from a seeded generator. The figures are the
Python render time, the page's size and, when a Chromium is there, the time from navigation
until the page is drawn.
"""

from __future__ import annotations

import json
import random
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ialp.trace import StepRecord, TraceWriter

__all__ = ["ViewFigure", "bench_view", "synthetic_run", "synthetic_trace"]

_OBJECTS = (
    ("wooden_table", "surface"),
    ("black_table", "surface"),
    ("white_table", "surface"),
    ("floor", "surface"),
    ("coat_stand", "hanger"),
    ("bookshelf", "shelf"),
    ("drawer", "sliding"),
    ("door", "hinged"),
    ("user", "person"),
    ("paper_box", "portable"),
    ("blue_jacket", "portable"),
    ("pill_box", "portable"),
    ("book", "portable"),
    ("blue_bucket", "heavy"),
)
_GROUNDING = ("at", "find", "detected", "graspable", "reachable", "placeable")
_SOURCES = {
    "at": "perception:visit-record",
    "find": "perception:voxel-map+a*",
    "detected": "perception:segmentation",
    "graspable": "privileged:grasp",
    "reachable": "privileged:reach",
    "placeable": "privileged:place",
}
_ACTIONS = ("move", "scan", "grasp", "place")
_FAILURES = ("not_seen", "not_in_reach", "grasp_slipped", "blocked")


def _problem(atoms: list[str], goal: str) -> str:
    objs = "\n".join(f"        {n} - {t}" for n, t in _OBJECTS)
    init = "\n".join(f"        {a}" for a in atoms)
    return (
        f"(define (problem current)\n    (:domain room)\n    (:objects\n{objs}\n    )\n"
        f"    (:init\n{init}\n    )\n    (:goal {goal})\n)\n"
    )


def _step(rng: random.Random, n: int, k: int) -> StepRecord:
    names = [o for o, _ in _OBJECTS]
    facts = []
    for pred in _GROUNDING:
        for o in rng.sample(names, 6):
            facts.append(
                {
                    "atom": f"({pred} {o})",
                    "value": rng.random() < 0.5,
                    "source": _SOURCES[pred],
                    "confidence": 1.0,
                    "evidence": {"mechanism": _SOURCES[pred].split(":")[1], "distance_m": 1.5},
                }
            )
    for _ in range(4):
        a, b = rng.sample(names, 2)
        p = rng.random()
        facts.append(
            {
                "atom": f"(on {a} {b})",
                "value": p > 0.5,
                "source": "llm",
                "confidence": max(p, 1 - p),
                "evidence": {"p_true": p},
            }
        )
    atoms = sorted(f["atom"] for f in facts if f["value"])
    cands = []
    for j in range(k):
        act = f"({rng.choice(_ACTIONS)} {rng.choice(names)})"
        toks = [[t, -rng.random() * 2] for t in ("(", act[1:5], " ", act[6:], ")")]
        lp = sum(t[1] for t in toks)
        verdict = "ok" if j == 0 or rng.random() < 0.5 else "infeasible"
        cands.append(
            {
                "text": act,
                "action": act,
                "logprob": lp,
                "prob": 2.718281828**lp,
                "n_tokens": len(toks),
                "origin": "sample",
                "round": 0,
                "verdict": verdict,
                "reason": "" if verdict == "ok" else f"precondition {act} does not hold",
                "score": lp,
                "components": {},
                "tokens": toks,
            }
        )
    ok = rng.random() > 0.15
    chosen = cands[0]["action"]
    return StepRecord(
        step=n,
        observation={"step": n - 1, "objects": [f"{a} - {b}" for a, b in _OBJECTS]},
        facts=tuple(facts),
        problem=_problem(atoms, "(on paper_box black_table)"),
        decision={
            "action": chosen,
            "reason": "highest token log-probability",
            "rounds": 1,
            "llm_calls": 1,
            "seconds": 0.5,
            "candidates": cands,
        },
        outcome={
            "action": chosen,
            "ok": ok,
            "failure": "" if ok else rng.choice(_FAILURES),
            "about": [],
            "reason": "done" if ok else "failed",
            "durations": {"navigation": 4.0},
            "modelled": True,
        },
        timings={"planning_s": 0.5, "llm_s": 0.5, "augment_s": 0.0, "skill_wall_s": 0.001},
        tokens={"prompt": 2300, "cached": 1900, "evaluated": 400, "completion": 40},
        llm_calls=1,
        augment={"goal": "(on paper_box black_table)", "relations": "asked"},
    )


def synthetic_trace(path: Path, steps: int, *, seed: int = 0, k: int = 4) -> Path:
    """Write a synthetic trace of ``steps`` steps to ``path`` (see the module's note)."""
    rng = random.Random(seed)
    with TraceWriter(path) as w:
        w.write(
            {
                "kind": "episode",
                "schema": "ialp.trace/1",
                "task": "place_box",
                "instruction": "synthetic trace for timing",
                "world": "synthetic",
                "seed": seed,
                "max_steps": steps,
                "planner": "synthetic",
                "llm": "none",
            }
        )
        for n in range(1, steps + 1):
            w.step(_step(rng, n, k))
        w.write(
            {
                "kind": "result",
                "task": "place_box",
                "success": False,
                "goal_reached": False,
                "ended_by": "step-limit",
                "steps": steps,
            }
        )
    return path


def synthetic_run(folder: Path, episodes: int, *, steps: int = 8, seed: int = 0) -> Path:
    """A run folder of ``episodes`` episodes: ``episodes.jsonl`` and one trace each."""
    rng = random.Random(seed)
    folder.mkdir(parents=True, exist_ok=True)
    tasks = ("place_box", "take_jacket", "take_pillbox", "insert_book", "lift_bucket")
    rows = []
    for e in range(episodes):
        task = tasks[e % len(tasks)]
        trace = folder / "traces" / f"default-{task}-{e}.jsonl"
        synthetic_trace(trace, steps, seed=seed + e)
        ok = rng.random() < 0.4
        rows.append(
            {
                "task": task,
                "success": ok,
                "goal_reached": ok,
                "ended_by": "stop",
                "steps": steps,
                "llm_calls": steps,
                "planning_s": 0.5 * steps,
                "failed_skills": 0,
                "trace": str(trace),
                "mode": "default",
                "planner": "synthetic",
                "model": "none",
            }
        )
    (folder / "episodes.jsonl").write_text(
        "".join(json.dumps(r) + "\n" for r in rows), encoding="utf-8"
    )
    return folder


@dataclass(frozen=True)
class ViewFigure:
    figure: str
    value: float | None
    unit: str
    target: str
    note: str = ""


def bench_view(
    work: Path, *, steps: int = 1000, episodes: int = 500, browser: bool = True
) -> list[ViewFigure]:
    """Make the synthetic inputs in ``work`` and time rendering and opening them."""
    from ialp.view.page import write_trace_page
    from ialp.view.runs import write_run_page

    trace = synthetic_trace(work / f"trace-{steps}.jsonl", steps)
    t = time.perf_counter()
    page = write_trace_page(trace)
    render_trace = time.perf_counter() - t
    run = synthetic_run(work / f"run-{episodes}", episodes)
    t = time.perf_counter()
    index, _ = write_run_page(run)
    render_run = time.perf_counter() - t
    t = time.perf_counter()
    write_run_page(run / "traces", work / "loose.html")  # no episodes.jsonl: each trace read
    render_loose = time.perf_counter() - t
    figs = [
        ViewFigure(f"render the page of a {steps}-step trace (Python)", render_trace, "s", ""),
        ViewFigure("  its size", page.stat().st_size / 2**20, "MiB", ""),
        ViewFigure(f"list a run of {episodes} episodes (Python)", render_run, "s", ""),
        ViewFigure(
            f"  the same {episodes} traces without episodes.jsonl (first and last lines read)",
            render_loose,
            "s",
            "",
        ),
    ]
    opened: dict[str, Any] = {}
    note = ""
    if browser:
        from ialp.view.browser import find_chromium

        exe = find_chromium()
        if exe is None:
            note = "no Chromium on this machine"
        else:
            from playwright.sync_api import sync_playwright

            from ialp.view.browser import launch, open_page

            with sync_playwright() as p:
                b = launch(p, exe)
                open_page(b, page)  # a first tab warms the browser up; not counted
                opened["trace"] = open_page(b, page)
                opened["run"] = open_page(b, index)
                b.close()
    for key, label, total in (
        ("trace", f"open the {steps}-step trace in Chromium", render_trace),
        ("run", f"open the {episodes}-episode listing in Chromium", render_run),
    ):
        load = opened.get(key)
        figs.append(
            ViewFigure(
                label,
                None if load is None else load.seconds,
                "s",
                "",
                note or ("" if load is None or not load.errors else f"errors: {load.errors}"),
            )
        )
        if load is not None:
            figs.append(
                ViewFigure(
                    "  render + open, end to end",
                    total + load.seconds,
                    "s",
                    "< 2",
                    "met" if total + load.seconds < 2 else "NOT met",
                )
            )
    return figs
