"""``ialp bench grounding``: map perception's predicates against the simulator's ground truth.

For each scene (the paper's room and the studio layout) and seed, the simulated room is reset
with ``perception=map`` (seed 0 as written, later seeds with the portable objects moved to
seeded free spots), the robot maps the room from its start, then is put at seeded free poses;
at each it observes, scans a nearby object, and every ``find``/``at``/``detected`` fact over the
task's objects is compared with the truth:

* ``find X``: X is not shut in a drawer and a path to a pose facing it exists on the room's
  true grid;
* ``at X``: the base's true centre is within 1 m of X's true footprint (1.3 m for a person);
* ``detected X``: at least 30 pixels of X are in the true segmentation of the scan's frame.

Precision and recall per predicate, with and without recognition faults, and the time the
three predicates take together per step.
"""

from __future__ import annotations

import json
import math
import statistics
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ialp.bench.grounding_counts import Counts, GroundingReport

__all__ = ["Counts", "GroundingReport", "measure_reach_map", "run_grounding"]

PREDICATES = ("find", "at", "detected")


def _truth(world: Any, pred: str, name: str, look: Any) -> bool:
    from ialp.sim import perception

    with world.privileged_only():
        if pred == "at":
            return perception.near(world, name)
        if pred == "find":
            return not perception.enclosed_in_closed(world, name) and bool(
                world.approach_poses(name)
            )
    if look is None:
        return False
    ids = [i for i, n in look.labels.items() if n == name]
    return bool(ids) and int(np.isin(look.segmentation, ids).sum()) >= world.mapper.min_pixels


def run_grounding(
    *,
    scenes: Sequence[str] = ("room", "studio"),
    seeds: int = 3,
    poses: int = 6,
    predicates: Sequence[str] = PREDICATES,
    miss_rate: float = 0.0,
    confusion_rate: float = 0.0,
    lookup: str = "minilm",
    task: str = "take_pillbox",
    first_seed: int = 0,
    pictures: Path | None = None,
    progress: Any = None,
) -> GroundingReport:
    from ialp.bench.grounding_manip import MANIPULATION, run_manipulation
    from ialp.errors import ConfigError
    from ialp.sim import perception as sim_perception
    from ialp.sim.world import SimConfig, SimWorld
    from ialp.tasks import get_task

    unknown = sorted(set(predicates) - set(PREDICATES) - set(MANIPULATION))
    if unknown:
        raise ConfigError(
            f"bench grounding: unknown predicate(s) {', '.join(unknown)}; accepted: "
            + ", ".join((*PREDICATES, *MANIPULATION))
        )
    if set(predicates) <= set(MANIPULATION):
        return run_manipulation(
            scenes=scenes,
            seeds=seeds,
            poses=poses,
            predicates=predicates,
            miss_rate=miss_rate,
            confusion_rate=confusion_rate,
            lookup=lookup,
            task=task,
            first_seed=first_seed,
            pictures=None if pictures is None else pictures / "manipulation",
            progress=progress,
        )
    if set(predicates) & set(MANIPULATION):
        raise ConfigError(
            "bench grounding: run find/at/detected and graspable/reachable/placeable "
            "separately (they are judged with different protocols)"
        )
    cond = f"miss {miss_rate:g}, confusion {confusion_rate:g}"
    report = GroundingReport(cond, {p: Counts() for p in predicates})
    tk = get_task(task)
    names = [o.name for o in tk.objects]
    for scene in scenes:
        for seed in range(first_seed, first_seed + seeds):
            world = SimWorld(
                SimConfig(
                    scene=scene,
                    perception="map",
                    miss_rate=miss_rate,
                    confusion_rate=confusion_rate,
                    lookup=lookup,
                    shuffle=seed > 0,
                )
            )
            try:
                world.reset(tk, seed=seed)
                rng = np.random.default_rng(1000 + seed)
                grid = world._grid
                free = np.argwhere(grid.free)
                for k in range(poses):
                    i, j = free[int(rng.integers(len(free)))]
                    x, y = grid.center((int(i), int(j)))
                    world._robot.base = np.array([x, y, float(rng.uniform(-math.pi, math.pi))])
                    world._base_error = np.zeros(3)
                    world._apply_robot()
                    world._detected.clear()
                    world.mapper.forget_view()
                    world.observe()
                    near = [n for n in names if world.robot_near(n)]
                    look = None
                    if near:
                        target = near[int(rng.integers(len(near)))]
                        from ialp.pddl.model import GroundAction

                        world.execute(GroundAction("scan", (target,)))
                        look = world.mapper.view_frame
                    t0 = time.perf_counter()
                    world.mapper._plans.clear()
                    facts = {
                        (p, n): sim_perception._from_map(world, p, n)
                        for p in predicates
                        for n in names
                    }
                    report.step_seconds.append(time.perf_counter() - t0)
                    for (p, n), (value, evidence, _c) in facts.items():
                        truth = _truth(world, p, n, look)
                        report.counts[p].add(bool(value), truth)
                        if bool(value) != truth:
                            report.errors.append(
                                {
                                    "scene": scene,
                                    "seed": seed,
                                    "pose": k,
                                    "atom": f"({p} {n})",
                                    "predicted": bool(value),
                                    "truth": truth,
                                    "evidence": evidence,
                                }
                            )
                    if pictures is not None and seed == first_seed and k == 0:
                        from ialp.grounding.pictures import write_pictures

                        write_pictures(world, pictures / f"{scene}-{cond.replace(', ', '_')}")
                    if progress is not None:
                        progress()
            finally:
                world.close()
    return report


def markdown(
    reports: Sequence[GroundingReport],
    *,
    scenes: Sequence[str],
    seeds: int,
    poses: int,
    first_seed: int = 0,
) -> str:
    manip = any(p in ("graspable", "reachable", "placeable") for r in reports for p in r.counts)
    protocol = (
        "targets drawn among the items, openables and surfaces, the robot near its move pose "
        "(one time in three 25-50 cm further back), every judged atom over the task's 14 objects"
        if manip
        else "every atom over the task's 14 objects"
    )
    lines = [
        f"Grounding predicates from the robot's map against the simulator's truth: scenes "
        f"{', '.join(scenes)}, seeds {first_seed}–{first_seed + seeds - 1} each (seed 0 as "
        f"written, other seeds with the portable objects moved), {poses} robot poses per seed, "
        f"{protocol}.",
        "",
        "| recognition | predicate | atoms | true | precision | recall |",
        "|---|---|---|---|---|---|",
    ]
    for rep in reports:
        for r in rep.rows():
            lines.append(
                f"| {r['condition']} | {r['predicate']} | {r['n']} | {r['positives']} | "
                f"{r['precision']:.3f} | {r['recall']:.3f} |"
            )
    lines.append("")
    for rep in reports:
        if rep.step_seconds:
            lines.append(
                f"{rep.condition}: the {', '.join(rep.counts)} predicates over 14 objects take "
                f"{1000 * statistics.median(rep.step_seconds):.0f} ms per step (median; "
                f"max {1000 * max(rep.step_seconds):.0f} ms)."
            )
        ex = rep.extra
        if ex.get("chosen_grasp_tried"):
            lines.append(
                f"{rep.condition}: the grasp or handle graspable chose lifted or opened the "
                f"target in {ex['chosen_grasp_lifted']}/{ex['chosen_grasp_tried']} judged "
                f"cases; {ex.get('unobserved_prior', 0)} judged atoms were answered by the "
                "convention for objects not seen closely yet; "
                f"{ex.get('far_unobserved_left_out', 0)} far reachable atoms of unseen objects "
                "were left out."
            )
        if ex.get("reach_map"):
            r = ex["reach_map"]
            lines.append(
                f"Reachability map ({r['arm']} arm, {r['samples']:,} joint samples, "
                f"{r['cells']:,} cells): built in {r['build_s']:.1f} s; lookup "
                f"{r['lookups_per_s']:,.0f} poses/s (roll-free), "
                f"{r['lookups6_per_s']:,.0f} poses/s (6D)."
            )
    return "\n".join(lines) + "\n"


def write(reports: Sequence[GroundingReport], out: Path, text: str) -> dict[str, Path]:
    out.mkdir(parents=True, exist_ok=True)
    paths = {
        "markdown": out / "grounding.md",
        "rows": out / "grounding.json",
        "errors": out / "grounding-errors.jsonl",
    }
    paths["markdown"].write_text(text, encoding="utf-8")
    paths["rows"].write_text(
        json.dumps([r for rep in reports for r in rep.rows()], indent=1), encoding="utf-8"
    )
    with paths["errors"].open("w", encoding="utf-8") as fh:
        for rep in reports:
            for e in rep.errors:
                fh.write(json.dumps({"condition": rep.condition, **e}, default=str) + "\n")
    return paths


def measure_reach_map(
    samples: int = 2_000_000, robot: str = "tiago_dual", arm: str = "right"
) -> dict[str, Any]:
    """Build the reachability map afresh (not from the cache) and time it, and time lookups of
    a million poses drawn from other joint samples."""
    from ialp.grounding.reachability import Chain, ReachParams, build_map
    from ialp.sim.robot import Kinematics

    kin = Kinematics(robot, arm)
    chain = Chain(kin.model, kin.frame)
    m = build_map(chain, ReachParams(samples=samples))
    rng = np.random.default_rng(12345)
    q = rng.uniform(chain.lower, chain.upper, (1_000_000, len(chain.lower)))
    pos, rot = chain.fk(q)
    t = time.perf_counter()
    n, _ = m.lookup(pos, rot[:, :, 0])
    roll_free = time.perf_counter() - t
    t = time.perf_counter()
    m.lookup(pos, rot[:, :, 0], rot)
    six = time.perf_counter() - t
    return {
        "arm": arm,
        "samples": samples,
        "cells": len(m),
        "build_s": m.build_seconds,
        "lookups_per_s": len(pos) / roll_free,
        "lookups6_per_s": len(pos) / six,
        "hit_rate_of_new_samples": float((n > 0).mean()),
    }
