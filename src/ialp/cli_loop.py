"""CLI commands of the LLM layer and the closed loop (registered by :mod:`ialp.cli`)."""

from __future__ import annotations

import argparse
import time
from contextlib import nullcontext
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.live import Live
from rich.table import Table

from ialp.errors import ConfigError, UnknownNameError

# --- shared options ------------------------------------------------------------------------


def add_llm_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("LLM")
    g.add_argument("--llm", metavar="BACKEND", help="llama-cpp (default), openai, ...")
    g.add_argument("--model", help="model name (llama-cpp: smollm2-135m, gemma3-270m)")
    g.add_argument("--base-url", help="OpenAI-compatible endpoint (with --llm openai)")
    g.add_argument("--llm-config", metavar="FILE", help="TOML file with backend options")
    g.add_argument(
        "--llm-option",
        metavar="KEY=VALUE",
        action="append",
        default=[],
        help="any backend option (repeatable), e.g. n_threads=2",
    )


def _parse_value(v: str) -> Any:
    low = v.lower()
    if low in ("true", "false"):
        return low == "true"
    for cast in (int, float):
        try:
            return cast(v)
        except ValueError:
            pass
    return v


def _options(items: list[str], flag: str) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for item in items:
        if "=" not in item:
            raise ConfigError(f"{flag} expects KEY=VALUE, got {item!r}")
        k, v = item.split("=", 1)
        out[k.strip()] = _parse_value(v.strip())
    return out


def make_world(args: argparse.Namespace) -> Any:
    """The world of the run's settings with its options; the symbolic world's
    ``--skill-failure``/``--percept-noise`` are options of that world (another world that has
    no such option refuses them, saying which it accepts)."""
    from ialp.world import WORLDS

    settings = settings_from(args)
    return WORLDS.make(settings.world, **settings.world_options)


def make_llm(args: argparse.Namespace) -> Any:
    from ialp.llm import make_backend

    overrides = _options(args.llm_option, "--llm-option")
    if args.model:
        overrides["model"] = args.model
    if args.base_url:
        overrides["base_url"] = args.base_url
    config_file = args.llm_config or getattr(args, "config", None)
    return make_backend(args.llm, config_file=config_file, **overrides)


def add_planner_options(p: argparse.ArgumentParser, *, agent: bool = True) -> None:
    """The planner, augmentation and agent flags (``--config FILE`` holds the same settings
    in ``[planner]``/``[augment]``/``[agent]``/``[world]`` tables, see :mod:`ialp.settings`)."""
    from ialp.augment.goal import GOAL_METHODS
    from ialp.planner import PRESETS, SCORES, SELECTIONS, VARIANTS

    g = p.add_argument_group("planner")
    g.add_argument(
        "--planner",
        choices=sorted(PRESETS),
        help="preset: default (the h_add heuristic chooses), llm (the best LLM-choosing "
        "configuration) or paper (the published method)",
    )
    g.add_argument("--paper", action="store_true", help="same as --planner paper")
    g.add_argument("--variant", choices=VARIANTS, help="ialp, no-feasibility, ... (ablations)")
    g.add_argument("--k", type=int, help="candidates sampled per step (paper: 4)")
    g.add_argument("--selection", choices=SELECTIONS)
    g.add_argument("--constrained", action=argparse.BooleanOptionalAction, default=None)
    g.add_argument("--examples", type=int, help="in-context worked examples")
    g.add_argument("--score", choices=SCORES)
    g = p.add_argument_group("augmentation")
    g.add_argument(
        "--faithful", action="store_true", default=None, help="every paper prompt every step"
    )
    g.add_argument(
        "--goal",
        choices=GOAL_METHODS,
        help="how the goal is found: generate (the paper; default with --paper), score, or "
        "score-pmi (default)",
    )
    g.add_argument(
        "--vlm",
        metavar="BACKEND[:MODEL]",
        help="a vision-language backend for holding/opened from camera frames, e.g. "
        "openai:gpt-4o (worlds without cameras use the robot's sensors)",
    )
    g.add_argument("--vlm-base-url", help="the VLM's OpenAI-compatible endpoint")
    if agent:
        g = p.add_argument_group("agent")
        g.add_argument(
            "--max-failures",
            type=int,
            help="failures in a row after which an action is refused until another succeeds "
            "(default 2)",
        )
        g.add_argument(
            "--avoid-cycles",
            action=argparse.BooleanOptionalAction,
            default=None,
            help="refuse an action already done from the same believed state (default on)",
        )
    p.add_argument(
        "--config",
        metavar="FILE",
        help="TOML file with [planner], [augment], [agent], [world] and [llm] settings "
        "(flags win over it, it wins over IALP_* environment variables)",
    )


def settings_from(args: argparse.Namespace) -> Any:
    """The run's settings from the flags given, the ``--config`` file and the environment
    (:func:`ialp.settings.resolve_run`): the one place flags are turned into configuration."""
    from ialp.settings import resolve_run

    planner: dict[str, Any] = {}
    preset = getattr(args, "planner", None)
    if getattr(args, "paper", False):
        if preset not in (None, "paper"):
            raise ConfigError(f"--paper and --planner {preset} contradict each other")
        preset = "paper"
    if preset is not None:
        planner["preset"] = preset
    for k in ("variant", "k", "selection", "constrained", "examples", "score"):
        if getattr(args, k, None) is not None:
            planner[k] = getattr(args, k)
    planner["seed"] = getattr(args, "seed", 0)
    augment: dict[str, Any] = {}
    if getattr(args, "faithful", None):
        augment["faithful"] = True
    if getattr(args, "goal", None):
        augment["goal"] = args.goal
    agent: dict[str, Any] = {}
    for k in ("max_failures", "avoid_cycles", "max_steps"):
        if getattr(args, k, None) is not None:
            agent[k] = getattr(args, k)
    world: dict[str, Any] = {}
    if getattr(args, "world", None) is not None:
        world["name"] = args.world
    options = _options(getattr(args, "world_option", []), "--world-option")
    for key in ("skill_failure", "percept_noise"):
        if getattr(args, key, None) is not None and hasattr(args, "world_option"):
            options[key] = getattr(args, key)
    if options:
        world["options"] = options
    return resolve_run(
        {"planner": planner, "augment": augment, "agent": agent, "world": world},
        config_file=getattr(args, "config", None),
    )


def make_vlm(args: argparse.Namespace) -> Any:
    """The ``--vlm BACKEND[:MODEL]`` backend, or ``None``."""
    spec = getattr(args, "vlm", None)
    if not spec:
        if getattr(args, "vlm_base_url", None):
            raise ConfigError("--vlm-base-url has no effect without --vlm BACKEND[:MODEL]")
        return None
    from ialp.llm import make_backend

    name, _, model = spec.partition(":")
    overrides: dict[str, Any] = {"model": model} if model else {}
    if getattr(args, "vlm_base_url", None):
        overrides["base_url"] = args.vlm_base_url
    return make_backend(name, **overrides)


# --- ialp run ------------------------------------------------------------------------------


def cmd_run(args: argparse.Namespace, out: Console) -> int:
    from ialp.loop import run_episode
    from ialp.planner.agent import IALPPlanner
    from ialp.tasks import get_task
    from ialp.world import WORLDS

    task = get_task(args.task)
    judged = args.instruction is None
    if not judged:
        from dataclasses import replace as _replace

        task = _replace(task, instruction=args.instruction)
    settings = settings_from(args)
    cfg = settings.planner
    world = WORLDS.make(settings.world, **settings.world_options)
    trace = Path(args.trace) if args.trace else _default_trace(task.name)
    with out.status("loading the LLM..."):
        # every variant still uses the LLM to augment the instruction (LLM+P style)
        backend = make_llm(args)
        vlm = make_vlm(args)
    name = "-" if backend is None else f"{backend.name}:{backend.model}"
    out.print(f"[bold]{task.title}[/bold]: {task.instruction}")
    out.print(
        f"planner: {cfg.label()}    goal: {settings.augment.goal}    LLM: {name}    "
        f"world: {world.name}"
    )
    planner = IALPPlanner(
        backend,
        task.domain,
        cfg,
        settings.augment,
        vlm=vlm,
        task_name=task.name,
        max_failures=settings.agent.max_failures,
        avoid_cycles=settings.agent.avoid_cycles,
    )
    table = Table(expand=False)
    for col in ("step", "action", "candidates (probability, gate)", "outcome", "calls", "s"):
        table.add_column(col, overflow="fold")
    t_start = time.perf_counter()

    def on_step(step: int, d: Any, r: Any) -> None:
        if not args.detail:  # two lines a step at the terminal's width
            from ialp.view.console import step_lines

            style = "red" if not r.ok and d.action.name not in ("stop", "alert") else None
            line1, line2 = step_lines(step, d, r, width=max(40, out.width))
            out.print(line1, markup=False, style=style)
            out.print(line2, markup=False, style="dim")
            return
        top = sorted(d.candidates, key=lambda c: c.score if c.passed else -1e9, reverse=True)[:3]

        def show(c: Any) -> str:
            name = c.action or c.text.strip()[:24]
            if c.origin == "null":  # no LLM: the heuristic's value, not a probability
                h = c.components.get("h")
                return f"{name} h={h:g}" if h is not None else f"{name}"
            return f"{name} {c.prob:.2f} {'ok' if c.passed else c.verdict}"

        cands = ", ".join(show(c) for c in top)
        outcome = "[green]ok[/green]" if r.ok else f"[red]{r.reason}[/red]"
        if d.action.name in ("stop", "alert"):
            outcome = d.reason
        table.add_row(
            str(step), str(d.action), cands or "-", outcome, str(d.llm_calls), f"{d.seconds:.1f}"
        )

    try:
        if not args.detail:
            from ialp.view.console import LEGEND

            out.print(LEGEND, markup=False, style="dim")
        live = Live(table, console=out, refresh_per_second=4) if args.detail else nullcontext()
        with live:
            res = run_episode(
                world,
                planner,
                task,
                max_steps=settings.agent.max_steps,
                seed=args.seed,
                trace_path=trace,
                on_step=on_step,
                header={"planner": cfg.label(), "llm": name},
            )
    finally:
        for b in (backend, vlm):
            if b is not None:
                b.close()
    verdict = "[green]SUCCESS[/green]" if res.success else "[red]FAILURE[/red]"
    reached = f"goal reached: {res.goal_reached}"
    if not judged:  # the task's gold goal belongs to its own instruction
        verdict, reached = "DONE", "not judged (--instruction replaced the task's own)"
    out.print(
        f"{verdict}: ended by {res.ended_by} after {res.steps} steps; {reached}; "
        f"{res.llm_calls} LLM calls; planning {res.planning_s:.1f} s; "
        f"wall {time.perf_counter() - t_start:.1f} s"
    )
    out.print(f"trace: {trace}")
    episode_files(world, trace, frames=args.save_frames, out=out)
    world.close()
    return 0 if res.success or not judged else 1


def episode_files(world: Any, trace: Path, *, frames: bool, out: Console) -> None:
    """After an episode in a world with a camera: the frames (when asked) next to the trace
    and the top-down map of the room with the robot's path."""
    if not hasattr(world, "frames_log"):
        if frames:
            out.print(f"[yellow]--save-frames: the {world.name} world has no camera[/yellow]")
        return
    from ialp.sim.report import save_frames, top_down_map

    stem = trace.with_suffix("")
    if frames:
        files = save_frames(world, Path(f"{stem}-frames"))
        out.print(f"frames: {len(files)} images in {stem}-frames/")
    out.print(f"map: {top_down_map(world, Path(f'{stem}-map.png'))}")


def _default_trace(task: str) -> Path:
    stamp = time.strftime("%Y%m%d-%H%M%S")
    return Path("runs") / f"{task}-{stamp}.jsonl"


# --- ialp bench ablation / episodes / llm --------------------------------------------------


def cmd_bench_ablation(args: argparse.Namespace, out: Console) -> int:
    from rich.progress import Progress

    from ialp.bench.ablation import (
        ABLATION_CONFIGS,
        NULL_CONFIGS,
        OutcomeLog,
        markdown_table,
        run_ablation,
        write_ablation,
    )
    from ialp.planner import NULL_VARIANTS

    if args.summarize:
        from ialp.bench.ablation import read_outcomes, summarize

        rows = summarize(read_outcomes(Path(args.summarize)))
        out.print(markdown_table([r for r in rows if r.task == "all" or args.per_task]))
        return 0
    configs = list(args.configs or ABLATION_CONFIGS)
    for c in configs:
        if c not in ABLATION_CONFIGS:
            raise UnknownNameError("ablation configuration", c, ABLATION_CONFIGS)
    # every LLM row is read against the baselines decided on the same sets
    configs = [*(c for c in NULL_CONFIGS if c not in configs), *configs]
    needs_llm = args.objects == "instruction" or any(
        ABLATION_CONFIGS[c].variant not in NULL_VARIANTS for c in configs
    )
    if args.tasks:
        from ialp.tasks import iter_tasks

        iter_tasks(args.tasks)  # unknown task names fail before the model loads
    backend = make_llm(args) if needs_llm else None
    model = "-" if backend is None else f"{backend.name}:{backend.model}"
    out_dir = Path(args.out) / model.replace(":", "_").replace("/", "_") / args.objects
    log = OutcomeLog(out_dir / "outcomes.jsonl", model=model, seed=args.seed, space=args.objects)
    try:
        done = log.load(args.obs) if args.resume else []
        log.start(done)
        n_tasks = len(args.tasks) if args.tasks else 5
        total = len(configs) * n_tasks * args.obs
        if done:
            out.print(f"resuming: {len(done)} decisions already in {log.path}")
        spaces: dict[str, Any] = {}
        with Progress(console=out) as progress:
            bar = progress.add_task("ablation", total=total)
            rows, outcomes = run_ablation(
                backend,
                configs=configs,
                tasks=args.tasks or None,
                n_obs=args.obs,
                seed=args.seed,
                space=args.objects,
                progress=lambda desc, k: progress.update(bar, advance=k, description=desc),
                done=done,
                on_outcome=log.append,
                spaces_out=spaces,
            )
    finally:
        if backend is not None:
            backend.close()
    paths = write_ablation(
        rows, outcomes, out_dir, model=model, seed=args.seed, space=args.objects, spaces=spaces
    )
    out.print(markdown_table([r for r in rows if r.task == "all" or args.per_task], model=model))
    for k, p in paths.items():
        out.print(f"{k}: {p}")
    return 0


def cmd_bench_goals(args: argparse.Namespace, out: Console) -> int:
    from rich.progress import Progress

    from ialp.augment.goal import GOAL_METHODS
    from ialp.bench.goals import (
        load_goal_items,
        markdown_table,
        relation_table,
        run_goal_bench,
        run_relation_bench,
        write_goal_bench,
    )

    items_path = Path(args.items) if args.items else None
    if args.rescore:
        from ialp.bench.goals import rescore_goal_bench

        for folder, (model, outcomes, _) in rescore_goal_bench(
            Path(args.rescore), items_path=items_path
        ).items():
            out.print(markdown_table(outcomes, model=model))
            out.print(f"rewritten: {folder / 'goals.md'}, {folder / 'goals.jsonl'}")
        return 0
    methods = args.methods or list(GOAL_METHODS)
    for m in methods:
        if m not in GOAL_METHODS:
            raise UnknownNameError("goal method", m, GOAL_METHODS)
    from ialp.bench.goals import SPLITS

    splits = args.splits or list(SPLITS)
    for sp in splits:
        if sp not in SPLITS:
            raise UnknownNameError("split", sp, SPLITS)
    if args.reader_only:
        from ialp.bench.goals import by_file_table, run_reader_bench

        _, items = load_goal_items(items_path)
        total = sum(it.split in splits for it in items)
        with Progress(console=out) as progress:
            bar = progress.add_task("reader alone", total=total)
            outcomes = run_reader_bench(
                items_path=items_path,
                progress=lambda m: progress.update(bar, advance=1, description=m),
                splits=splits,
            )
        paths = write_goal_bench(outcomes, Path(args.out) / "reader-alone", model="no LLM")
        out.print(markdown_table(outcomes, model="the reader alone, on the true state, no LLM"))
        out.print(by_file_table(outcomes))
        for k, p in paths.items():
            out.print(f"{k}: {p}")
        return 0
    _, items = load_goal_items(items_path)  # bad items fail before the model loads
    items = [it for it in items if it.split in splits]
    backend = make_llm(args)
    model = f"{backend.name}:{backend.model}"
    try:
        with Progress(console=out) as progress:
            bar = progress.add_task("goals", total=len(methods) * len(items))
            outcomes = run_goal_bench(
                backend,
                methods=methods,
                items_path=items_path,
                progress=lambda m: progress.update(bar, advance=1, description=m),
                splits=splits,
            )
            relations = run_relation_bench(backend, methods=methods)
    finally:
        backend.close()
    paths = write_goal_bench(
        outcomes,
        Path(args.out) / model.replace(":", "_").replace("/", "_"),
        model=model,
        relations=relations,
    )
    out.print(markdown_table(outcomes, model=model))
    out.print(relation_table(relations, model=model))
    for k, p in paths.items():
        out.print(f"{k}: {p}")
    return 0


def cmd_bench_episodes(args: argparse.Namespace, out: Console) -> int:
    from dataclasses import replace

    from ialp.bench.episodes import (
        EPISODE_BASELINES,
        compare_markdown,
        run_episodes,
        write_episodes,
    )

    settings = settings_from(args)
    cfg = settings.planner
    world = args.world or "symbolic"
    if args.vlm:
        raise ConfigError(
            "--vlm has no effect in bench episodes: its worlds report no images to a VLM"
        )
    world_options = _options(args.world_option, "--world-option")
    if world != "symbolic" and (args.skill_failure is not None or args.percept_noise is not None):
        raise ConfigError(
            "--skill-failure/--percept-noise are the symbolic world's; for the "
            f"{world} world use --world-option (e.g. noise=true)"
        )
    backend = make_llm(args)  # augmentation needs it for every variant
    model = f"{backend.name}:{backend.model}"
    common: dict[str, Any] = {
        "tasks": args.tasks or None,
        "episodes": args.episodes,
        "skill_failure": 0.1 if args.skill_failure is None else args.skill_failure,
        "percept_noise": 0.0 if args.percept_noise is None else args.percept_noise,
        "world": world,
        "world_options": world_options,
        "seed": args.seed,
        "max_steps": args.max_steps,
        "faithful": settings.augment.faithful,
        "console": out,
        "goal": settings.augment.goal,
    }
    traces = Path(args.out) / model.replace(":", "_").replace("/", "_") / "traces"

    def trace_dir(variant: str) -> Path | None:  # one folder per planner: names would collide
        return traces / variant if args.traces else None

    try:
        report = run_episodes(
            backend, cfg, compare_faithful=args.compare_faithful,
            trace_dir=trace_dir(cfg.variant), **common,
        )  # fmt: skip
        baselines = [
            run_episodes(backend, replace(cfg, variant=name), trace_dir=trace_dir(name), **common)
            for name in (EPISODE_BASELINES if args.baselines else ())
            if name != cfg.variant
        ]
    finally:
        if backend is not None:
            backend.close()
    out_dir = Path(args.out) / model.replace(":", "_").replace("/", "_")
    paths = write_episodes(report, out_dir, model=model, baselines=baselines)
    out.print(report.markdown(model=model))
    if baselines:
        out.print(compare_markdown([report, *baselines], model=model))
    for k, p in paths.items():
        out.print(f"{k}: {p}")
    return 0


def cmd_bench_llm(args: argparse.Namespace, out: Console) -> int:
    from ialp.bench.llm import bench_llm_command

    return bench_llm_command(args.backends or None, args.k, out)


def add_world_options(p: argparse.ArgumentParser, *, default: str, example: str) -> None:
    """``--world``/``--world-option`` and the symbolic world's two shorthands."""
    p.add_argument("--world", help=f"world to run in (default: {default})")
    p.add_argument(
        "--world-option",
        metavar="KEY=VALUE",
        action="append",
        default=[],
        help=f"an option of the chosen world (repeatable), e.g. {example}",
    )


def register(sub: argparse._SubParsersAction, bsub: argparse._SubParsersAction) -> None:
    """Add ``ialp run`` and the LLM/loop benchmarks to the parser."""
    s = sub.add_parser("run", help="run a whole task in a world with the LLM planner")
    s.add_argument("task", help="task name (see `ialp tasks`) or a task .toml file")
    add_world_options(s, default="symbolic", example="skill_failure=0.1 or noise=true")
    s.add_argument(
        "--skill-failure", type=float, help="symbolic world: skill failure probability (0)"
    )
    s.add_argument(
        "--percept-noise", type=float, help="symbolic world: percept flip probability (0)"
    )
    s.add_argument("--max-steps", type=int, help="step limit of the episode (default 25)")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument(
        "--instruction",
        help="another instruction for the task's scene (the episode is then not judged)",
    )
    s.add_argument("--trace", help="trace file (default: runs/TASK-TIME.jsonl)")
    s.add_argument(
        "--save-frames",
        action="store_true",
        help="write the camera images of each step next to the trace (worlds with a camera)",
    )
    s.add_argument(
        "--detail",
        action="store_true",
        help="the full step table (every column, wrapped) instead of two lines per step",
    )
    add_llm_options(s)
    add_planner_options(s)
    s.set_defaults(func=cmd_run)

    b = bsub.add_parser("ablation", help="the paper's ablation over random observation sets")
    b.add_argument("--configs", nargs="*", help="configurations (default: all)")
    b.add_argument("--tasks", nargs="*", help="tasks (default: all five)")
    b.add_argument("--obs", type=int, default=20, help="observation sets per task (paper: 20)")
    b.add_argument("--seed", type=int, default=0)
    b.add_argument("--out", default="runs/bench", help="output folder")
    b.add_argument("--per-task", action="store_true", help="print per-task rows too")
    b.add_argument(
        "--summarize",
        metavar="OUTCOMES",
        help="print the table of an outcomes.jsonl file (an interrupted run, say) and exit",
    )
    b.add_argument(
        "--objects",
        choices=["instruction", "all", "relevant"],
        default="instruction",
        help="the problem's objects: those the augmentation extracts from the instruction "
        "(default, the paper's), every object of the room, or the gold goal's and reference "
        "plan's (drawn from the judge's data, for comparison only)",
    )
    b.add_argument(
        "--resume",
        action="store_true",
        help="keep the decisions already in OUT's outcomes.jsonl (same model, seed, objects, "
        "configuration and code) and make only the missing ones; the table covers both",
    )
    add_llm_options(b)
    b.set_defaults(func=cmd_bench_ablation)

    b = bsub.add_parser("episodes", help="seeded whole episodes in a world (default: symbolic)")
    b.add_argument("--tasks", nargs="*", help="tasks (default: all five)")
    b.add_argument("--episodes", type=int, default=5, help="episodes per task")
    add_world_options(b, default="symbolic", example="noise=true for sim")
    b.add_argument(
        "--skill-failure", type=float, help="symbolic world: skill failure probability (0.1)"
    )
    b.add_argument(
        "--percept-noise", type=float, help="symbolic world: percept flip probability (0)"
    )
    b.add_argument("--max-steps", type=int, default=25)
    b.add_argument("--seed", type=int, default=0)
    b.add_argument("--out", default="runs/bench", help="output folder")
    b.add_argument(
        "--compare-faithful",
        action="store_true",
        help="also run --faithful on one episode per task and print the time/token ratio",
    )
    b.add_argument(
        "--traces",
        action="store_true",
        help="write each episode's trace to OUT/MODEL/traces/PLANNER/ (for ialp view/report)",
    )
    b.add_argument(
        "--baselines",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="also run the uniform, heuristic and classical planners on the same episodes "
        "(default: on)",
    )
    add_llm_options(b)
    add_planner_options(b, agent=False)
    b.set_defaults(func=cmd_bench_episodes)

    b = bsub.add_parser("goals", help="how often the goal found from an instruction is right")
    b.add_argument("--methods", nargs="*", help="read, generate, score, score-pmi (default: all)")
    b.add_argument("--items", help="TOML file of instructions and goals (default: built in)")
    b.add_argument(
        "--splits",
        nargs="*",
        help="dev, held-out (default: both; tune on dev only)",
    )
    b.add_argument("--out", default="runs/bench", help="output folder")
    b.add_argument(
        "--rescore",
        metavar="DIR",
        help="judge the goals stored under DIR (goals.jsonl of an earlier run) again with "
        "today's rules, rewriting its tables; runs no model",
    )
    b.add_argument(
        "--reader-only",
        action="store_true",
        help="the reader and goal choice alone on each item's true initial state, no LLM "
        "(isolates the reading; the true state is privileged, so not a robot's figure)",
    )
    add_llm_options(b)
    b.set_defaults(func=cmd_bench_goals)

    b = bsub.add_parser("llm", help="LLM backend speed, memory and cache figures")
    b.add_argument("--backends", nargs="*", help="e.g. llama-cpp:smollm2-135m")
    b.add_argument("--k", type=int, default=4)
    b.set_defaults(func=cmd_bench_llm)
