"""``ialp replay`` and ``ialp bench sim``: executing plans as skills, and the simulator's
figures; and the files a simulated episode leaves (frames, top-down map)."""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.table import Table

from ialp.errors import ConfigError, IalpError

__all__ = ["register"]


def _plan_of(args: argparse.Namespace, task: Any) -> list[Any]:
    from ialp.pddl import parse_action

    if not args.plan:
        if not task.reference_plan:
            raise ConfigError(f"task {task.name} has no reference plan: give one with --plan FILE")
        return list(task.reference_plan)
    p = Path(args.plan)
    if not p.is_file():
        raise ConfigError(f"--plan: no file {p}")
    acts = []
    for i, line in enumerate(p.read_text().splitlines(), 1):
        line = line.split(";")[0].strip()
        if line:
            try:
                acts.append(parse_action(line, task.domain, task.objects))
            except IalpError as e:
                raise ConfigError(f"{p}:{i}: {e}") from None
    if not acts:
        raise ConfigError(f"--plan: {p} holds no action (one per line, e.g. '(move book)')")
    return acts


def cmd_replay(args: argparse.Namespace, out: Console) -> int:
    from ialp.cli_loop import _options
    from ialp.pddl.logic import holds
    from ialp.tasks import get_task
    from ialp.world import WORLDS

    task = get_task(args.task)
    plan = _plan_of(args, task)
    world = WORLDS.make(args.world or "sim", **_options(args.world_option, "--world-option"))
    table = Table(title=f"{task.title}: {task.instruction}")
    for col in ("step", "action", "outcome", "modelled s"):
        table.add_column(col)
    t0 = time.perf_counter()
    failed = 0
    try:
        with out.status("building the scene..."):
            world.reset(task, seed=args.seed)
        out.print(f"world {world.name}: ready in {time.perf_counter() - t0:.1f} s")
        if args.replan:
            from ialp.sim.replay import oracle_loop

            out.print(
                "[yellow]--replan: the oracle plans from the world's true state and the gold "
                "goal (a check of the world's skills, not a planner)[/yellow]"
            )
            done = oracle_loop(world, task)
            results = done.results
        else:
            from ialp.sim.replay import replay_plan

            results = replay_plan(world, task, plan, keep_going=args.keep_going).results
        for i, res in enumerate(results, 1):
            outcome = "[green]ok[/green]" if res.ok else f"[red]{res.reason}[/red]"
            table.add_row(str(i), str(res.action), outcome, f"{sum(res.durations.values()):.1f}")
        failed = sum(not r.ok for r in results)
        reached = holds(task.goal, world.true_state().atoms)
        out.print(table)
        verdict = "[green]goal reached[/green]" if reached else "[red]goal not reached[/red]"
        out.print(f"{verdict}; {failed} failed step(s); wall {time.perf_counter() - t0:.1f} s")
        trace = Path(args.out or "runs") / f"replay-{task.name}-{time.strftime('%Y%m%d-%H%M%S')}"
        from ialp.cli_loop import episode_files

        episode_files(world, trace.with_suffix(".jsonl"), frames=args.save_frames, out=out)
    finally:
        world.close()
    return 0 if reached and (args.replan or not failed) else 1


def cmd_bench_sim(args: argparse.Namespace, out: Console) -> int:
    """Scene build time, one frame, one skill step, and episodes with the heuristic planner."""
    import ialp.sim  # noqa: F401  (selects the offscreen GL back end)
    from ialp.sim.build import build_scene
    from ialp.sim.scene import load_scene
    from ialp.sim.world import SimWorld
    from ialp.tasks import get_task, iter_tasks

    rows: list[dict[str, Any]] = []
    builds = []
    for _ in range(3):
        t = time.perf_counter()
        build_scene(load_scene("room"))
        builds.append(time.perf_counter() - t)
    rows.append(
        {
            "figure": "scene build + compile (room, TIAGo++)",
            "value": statistics.median(builds),
            "unit": "s",
            "target": "<= 5",
        }
    )
    world = SimWorld()
    task = get_task("place_box")
    t = time.perf_counter()
    world.reset(task)
    rows.append(
        {
            "figure": "first reset (build, kinematics, settle, first frame)",
            "value": time.perf_counter() - t,
            "unit": "s",
            "target": "",
        }
    )
    frames = []
    for _ in range(20):
        t = time.perf_counter()
        world.render()
        frames.append(time.perf_counter() - t)
    rows.append(
        {
            "figure": f"head frame {world.config.width}x{world.config.height} RGB+depth+seg",
            "value": statistics.median(frames) * 1000,
            "unit": "ms",
            "target": "<= 50",
        }
    )
    skill_walls: dict[str, float] = {}
    for name in [t.name for t in iter_tasks(None)]:
        tk = get_task(name)
        world.reset(tk)
        for a in tk.reference_plan:
            t = time.perf_counter()
            world.execute(a)
            skill_walls.setdefault(a.name, 0.0)
            skill_walls[a.name] = max(skill_walls[a.name], time.perf_counter() - t)
            world.observe()
    steps = sorted(skill_walls.items(), key=lambda kv: -kv[1])
    all_walls = list(skill_walls.values())
    rows.append(
        {
            "figure": "skill step wall time, median over skills (worst of 5 replays)",
            "value": statistics.median(all_walls),
            "unit": "s",
            "target": "<= 0.5",
        }
    )
    for k, v in steps:
        rows.append({"figure": f"  {k}", "value": v, "unit": "s", "target": "<= 0.5"})
    world.close()
    rows += _noisy_replays(args.seeds)
    if args.episodes:
        rows += _episode_rows(args, out)
    table = Table(title="ialp bench sim")
    for col in ("figure", "value", "unit", "target"):
        table.add_column(col)
    for r in rows:
        table.add_row(r["figure"], f"{r['value']:.3g}", r["unit"], r["target"])
    out.print(table)
    out_dir = Path(args.out)
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "sim.json").write_text(json.dumps(rows, indent=1))
    out.print(f"figures: {out_dir / 'sim.json'}")
    return 0


def _noisy_replays(seeds: int) -> list[dict[str, Any]]:
    """Each task with noise on (slips, localisation errors), the oracle replanning from the
    true state: how often the skills still carry it out."""
    from ialp.sim.replay import oracle_loop
    from ialp.sim.world import SimConfig, SimWorld
    from ialp.tasks import iter_tasks

    world = SimWorld(SimConfig(noise=True))
    rows = []
    total = 0
    try:
        for task in iter_tasks(None):
            ok = 0
            for seed in range(seeds):
                world.reset(task, seed=seed)
                ok += oracle_loop(world, task).reached
            total += ok
            rows.append(
                {
                    "figure": f"noise on, oracle replanning: {task.name} complete in "
                    f"{ok}/{seeds} seeds",
                    "value": ok / seeds,
                    "unit": "rate",
                    "target": "",
                }
            )
    finally:
        world.close()
    n = seeds * len(rows)
    rows.append(
        {
            "figure": f"noise on, oracle replanning: all tasks {total}/{n}",
            "value": total / max(1, n),
            "unit": "rate",
            "target": "most",
        }
    )
    return rows


def _episode_rows(args: argparse.Namespace, out: Console) -> list[dict[str, Any]]:
    from ialp.augment.augmenter import AugmentConfig
    from ialp.cli_loop import make_llm
    from ialp.loop import run_episode
    from ialp.planner import PlannerConfig
    from ialp.planner.agent import IALPPlanner
    from ialp.sim.world import SimWorld
    from ialp.tasks import iter_tasks

    backend = make_llm(args)
    rows = []
    world = SimWorld()
    try:
        for task in iter_tasks(None):
            planner = IALPPlanner(
                backend,
                task.domain,
                PlannerConfig(variant="heuristic"),
                AugmentConfig(),
                task_name=task.name,
            )
            t = time.perf_counter()
            res = run_episode(world, planner, task, max_steps=25, seed=0)
            wall = time.perf_counter() - t
            out.print(f"{task.name}: success {res.success}, {res.steps} steps, {wall:.1f} s")
            rows.append(
                {
                    "figure": f"episode {task.name} (heuristic; success {res.success}, "
                    f"{res.steps} steps)",
                    "value": wall,
                    "unit": "s",
                    "target": "",
                }
            )
    finally:
        world.close()
        if backend is not None:
            backend.close()
    return rows


def register(sub: argparse._SubParsersAction, bsub: argparse._SubParsersAction) -> None:
    from ialp.cli_loop import add_llm_options, add_world_options

    s = sub.add_parser(
        "replay", help="execute a plan (the task's reference plan or a file) as skills in a world"
    )
    s.add_argument("task", help="task name (see `ialp tasks`) or a task .toml file")
    add_world_options(s, default="sim", example="noise=true")
    s.add_argument("--plan", help="plan file: one action per line, e.g. (move book)")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--keep-going", action="store_true", help="go on after a failed step")
    s.add_argument(
        "--replan",
        action="store_true",
        help="instead of a plan, replan with the oracle from the world's true state after "
        "every step (checks that noisy skills can still carry the task out)",
    )
    s.add_argument("--save-frames", action="store_true", help="write the camera images too")
    s.add_argument("--out", help="folder for the map and frames (default: runs)")
    s.set_defaults(func=cmd_replay)

    b = bsub.add_parser("sim", help="simulator figures: build, frame, skill step, episodes")
    b.add_argument(
        "--episodes",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="also run the five tasks with the heuristic planner (default: on)",
    )
    b.add_argument("--seeds", type=int, default=5, help="noisy replays per task (default 5)")
    b.add_argument("--out", default="runs/bench", help="output folder")
    add_llm_options(b)
    b.set_defaults(func=cmd_bench_sim)
    register_grounding(bsub)


def cmd_bench_grounding(args: argparse.Namespace, out: Console) -> int:
    from rich.progress import Progress

    from ialp.bench.grounding import markdown, run_grounding, write

    preds = [p.strip() for p in args.predicates.split(",") if p.strip()]
    scenes = [s.strip() for s in args.scenes.split(",") if s.strip()]
    conditions = list(dict.fromkeys([(0.0, 0.0), (args.miss_rate, args.confusion_rate)]))
    reports = []
    out_dir = Path(args.out)
    with Progress(console=out) as progress:
        for miss, conf in conditions:
            bar = progress.add_task(
                f"miss {miss:g} confusion {conf:g}", total=len(scenes) * args.seeds * args.poses
            )
            reports.append(
                run_grounding(
                    scenes=scenes,
                    seeds=args.seeds,
                    poses=args.poses,
                    predicates=preds,
                    miss_rate=miss,
                    confusion_rate=conf,
                    lookup=args.lookup,
                    first_seed=args.first_seed,
                    pictures=out_dir / "grounding-pictures",
                    progress=lambda bar=bar: progress.advance(bar),
                )
            )
    if set(preds) & {"graspable", "reachable", "placeable"} and args.reach_samples:
        from ialp.bench.grounding import measure_reach_map

        out.print(f"building a reachability map of {args.reach_samples:,} samples (timed)...")
        reports[0].extra["reach_map"] = measure_reach_map(args.reach_samples)
    text = markdown(
        reports, scenes=scenes, seeds=args.seeds, poses=args.poses, first_seed=args.first_seed
    )
    out.print(text)
    for k, p in write(reports, out_dir, text).items():
        out.print(f"{k}: {p}")
    out.print(f"pictures: {out_dir / 'grounding-pictures'}")
    return 0


def register_grounding(bsub: argparse._SubParsersAction) -> None:
    b = bsub.add_parser(
        "grounding",
        help="map perception's find/at/detected (or graspable/reachable/placeable) against "
        "the simulator's truth",
    )
    b.add_argument("--predicates", default="find,at,detected")
    b.add_argument("--scenes", default="room,studio")
    b.add_argument("--seeds", type=int, default=3, help="seeds per scene (0: as written)")
    b.add_argument(
        "--first-seed",
        type=int,
        default=0,
        help="first seed (dev: 0, the seeds the method was tuned on; held-out: 100)",
    )
    b.add_argument("--poses", type=int, default=6, help="robot poses per seed")
    b.add_argument("--miss-rate", type=float, default=0.1, help="faulty condition's misses")
    b.add_argument("--confusion-rate", type=float, default=0.05, help="and its confusions")
    b.add_argument("--lookup", default="minilm", help="minilm (default) or words")
    b.add_argument(
        "--reach-samples",
        type=int,
        default=2_000_000,
        help="with graspable/reachable/placeable: build a reachability map of this many "
        "samples afresh and time it and its lookups (0: skip)",
    )
    b.add_argument("--out", default="runs/bench", help="output folder")
    b.set_defaults(func=cmd_bench_grounding)
