"""Seeded whole episodes in a world (the symbolic world by default, or the simulated room):
success with a confidence interval, steps, LLM calls, tokens and time per step, and a time
table shaped like the paper's."""

from __future__ import annotations

import json
import statistics
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.progress import Progress

from ialp.augment.augmenter import AugmentConfig
from ialp.bench.stats import wilson
from ialp.llm import Backend
from ialp.loop import EpisodeResult, run_episode
from ialp.planner import PlannerConfig
from ialp.planner.agent import IALPPlanner
from ialp.tasks import iter_tasks
from ialp.world.symbolic import SymbolicWorld, SymbolicWorldConfig

__all__ = [
    "EPISODE_BASELINES",
    "EpisodesReport",
    "compare_markdown",
    "run_episodes",
    "wilson",
    "write_episodes",
]

#: The planners every episode figure is read against: the same augmentation (the LLM finds
#: the goal and the relations), then no LLM in the choice of action.
EPISODE_BASELINES = ("uniform", "heuristic", "classical")


@dataclass
class EpisodesReport:
    config: str
    skill_failure: float
    percept_noise: float
    results: list[EpisodeResult] = field(default_factory=list)
    faithful: list[EpisodeResult] = field(default_factory=list)
    world: str = "symbolic"
    world_options: dict[str, Any] = field(default_factory=dict)

    def rows(self) -> list[dict[str, Any]]:
        out = []
        tasks = list(dict.fromkeys(r.task for r in self.results))
        for t in [*tasks, "all"]:
            rs = [r for r in self.results if t in ("all", r.task)]
            if not rs:
                continue
            k = sum(r.success for r in rs)
            lo, hi = wilson(k, len(rs))
            steps = [s for r in rs for s in r.planning_step_s]
            out.append(
                {
                    "task": t,
                    "episodes": len(rs),
                    "success": k / len(rs),
                    "ci_low": lo,
                    "ci_high": hi,
                    "steps": statistics.fmean(r.steps for r in rs),
                    "llm_calls_per_step": sum(r.llm_calls for r in rs) / max(1, len(steps)),
                    "prompt_tokens": statistics.fmean(r.prompt_tokens for r in rs),
                    "cached_tokens": statistics.fmean(r.cached_tokens for r in rs),
                    "generated_tokens": statistics.fmean(r.completion_tokens for r in rs),
                    "planning_s_per_step_median": statistics.median(steps) if steps else 0.0,
                    "navigation_s": statistics.fmean(
                        r.durations.get("navigation", 0.0) for r in rs
                    ),
                    "manipulation_s": statistics.fmean(
                        r.durations.get("manipulation", 0.0) + r.durations.get("perception", 0.0)
                        for r in rs
                    ),
                    "planning_s": statistics.fmean(r.planning_s for r in rs),
                }
            )
        return out

    def faithful_ratio(self) -> dict[str, float] | None:
        if not self.faithful:
            return None
        base = [r for r in self.results if r.task in {f.task for f in self.faithful}]
        base = [next(b for b in base if b.task == f.task) for f in self.faithful]

        def per_step(rs: Sequence[EpisodeResult], attr: str) -> float:
            steps = sum(r.steps for r in rs)
            if attr == "time":
                return sum(r.planning_s for r in rs) / max(1, steps)
            return sum(r.prompt_tokens - r.cached_tokens + r.completion_tokens for r in rs) / max(
                1, steps
            )

        return {
            "time_per_step": per_step(self.faithful, "time") / max(1e-9, per_step(base, "time")),
            "tokens_per_step": per_step(self.faithful, "tok") / max(1e-9, per_step(base, "tok")),
        }

    def markdown(self, *, model: str = "") -> str:
        rows = self.rows()
        if self.world == "symbolic":
            where = (
                f"symbolic world, skill failure {self.skill_failure}, percept noise "
                f"{self.percept_noise}"
            )
        else:
            opts = ", ".join(f"{k}={v}" for k, v in self.world_options.items())
            where = f"{self.world} world" + (f" ({opts})" if opts else "")
        lines = [
            f"Episodes: planner {self.config}, LLM {model}, {where}",
            "",
            "| task | episodes | success (95% CI) | steps | LLM calls/step | prompt tok "
            "(cached) | generated tok | planning s/step (median) |",
            "|---|---|---|---|---|---|---|---|",
        ]
        for r in rows:
            lines.append(
                f"| {r['task']} | {r['episodes']} | {100 * r['success']:.0f}% "
                f"({100 * r['ci_low']:.0f}–{100 * r['ci_high']:.0f}%) | {r['steps']:.1f} | "
                f"{r['llm_calls_per_step']:.2f} | {r['prompt_tokens']:.0f} "
                f"({r['cached_tokens']:.0f}) | {r['generated_tokens']:.0f} | "
                f"{r['planning_s_per_step_median']:.2f} |"
            )
        lines += [
            "",
            (
                "Time per episode, seconds (navigation and manipulation are the symbolic "
                "world's modelled skill durations; planning is measured):"
                if self.world == "symbolic"
                else f"Time per episode, seconds (navigation and manipulation computed by the "
                f"{self.world} world from path lengths, joint travel and speeds; planning is "
                "measured):"
            ),
            "",
            "| | " + " | ".join(r["task"] for r in rows) + " |",
            "|---|" + "---|" * len(rows),
        ]
        for key, label in (
            ("navigation_s", "Navigation"),
            ("manipulation_s", "Manipulation"),
            ("planning_s", "Planning"),
        ):
            lines.append(f"| {label} | " + " | ".join(f"{r[key]:.0f}" for r in rows) + " |")
        ratio = self.faithful_ratio()
        if ratio:
            lines += [
                "",
                f"--faithful vs default, per step: planning time x{ratio['time_per_step']:.2f}, "
                f"evaluated+generated tokens x{ratio['tokens_per_step']:.2f}",
            ]
        return "\n".join(lines) + "\n"


def run_episodes(
    backend: Backend,
    config: PlannerConfig,
    *,
    tasks: Sequence[str] | None = None,
    episodes: int = 5,
    skill_failure: float = 0.1,
    percept_noise: float = 0.0,
    seed: int = 0,
    max_steps: int = 25,
    faithful: bool = False,
    compare_faithful: bool = False,
    console: Console | None = None,
    trace_dir: Path | None = None,
    goal: str | None = "score-pmi",
    world: str = "symbolic",
    world_options: dict[str, Any] | None = None,
) -> EpisodesReport:
    """``episodes`` seeded episodes per task (seeds ``seed .. seed+episodes-1``); ``goal`` is
    the augmenter's goal method (:data:`ialp.augment.goal.GOAL_METHODS`); ``world`` a
    registered world with its ``world_options`` (``skill_failure``/``percept_noise`` are the
    symbolic world's)."""
    from ialp.world import WORLDS

    task_list = iter_tasks(tasks)
    report = EpisodesReport(
        f"{config.label()}; goal {goal}", skill_failure, percept_noise, world=world,
        world_options=dict(world_options or {}),
    )  # fmt: skip
    if world == "symbolic":
        the_world: Any = SymbolicWorld(
            SymbolicWorldConfig(skill_failure, percept_noise, **(world_options or {}))
        )
    else:
        the_world = WORLDS.make(world, **(world_options or {}))
    total = len(task_list) * episodes + (len(task_list) if compare_faithful else 0)
    with Progress(console=console, disable=console is None) as progress:
        bar = progress.add_task("episodes", total=total)
        for mode in ("default", "faithful") if compare_faithful else ("default",):
            for task in task_list:
                n = episodes if mode == "default" else 1
                for e in range(n):
                    progress.update(bar, description=f"{mode} {task.name} #{e}")
                    planner = IALPPlanner(
                        backend,
                        task.domain,
                        config,
                        AugmentConfig(
                            faithful=faithful or mode == "faithful",
                            seed=seed + e,
                            goal=None if (faithful or mode == "faithful") else goal,
                        ),
                        task_name=task.name,
                    )
                    trace = (
                        None
                        if trace_dir is None
                        else trace_dir / f"{mode}-{task.name}-{seed + e}.jsonl"
                    )
                    res = run_episode(
                        the_world, planner, task, max_steps=max_steps, seed=seed + e,
                        trace_path=trace,
                    )  # fmt: skip
                    (report.results if mode == "default" else report.faithful).append(res)
                    progress.advance(bar)
    the_world.close()
    return report


def compare_markdown(reports: Sequence[EpisodesReport], *, model: str = "") -> str:
    """One row per planner over all tasks: the LLM planner beside its baselines."""
    lines = [
        f"Episodes by planner (LLM {model}; every planner's goal and relations come from the "
        "same augmentation):",
        "",
        "| planner | episodes | success (95% CI) | succeeded tasks | steps | LLM calls/step | "
        "planning s/step (median) |",
        "|---|---|---|---|---|---|---|",
    ]
    for rep in reports:
        rows = rep.rows()
        if not rows:
            continue
        r = rows[-1]
        won = sorted({x.task for x in rep.results if x.success})
        lines.append(
            f"| {rep.config} | {r['episodes']} | {round(r['success'] * r['episodes'])}/"
            f"{r['episodes']}: {100 * r['success']:.0f}% ({100 * r['ci_low']:.0f}–"
            f"{100 * r['ci_high']:.0f}%) | {', '.join(won) or '-'} | {r['steps']:.1f} | "
            f"{r['llm_calls_per_step']:.2f} | {r['planning_s_per_step_median']:.2f} |"
        )
    return "\n".join(lines) + "\n"


def write_episodes(
    report: EpisodesReport,
    out_dir: Path,
    *,
    model: str,
    baselines: Sequence[EpisodesReport] = (),
) -> dict[str, Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = {"markdown": out_dir / "episodes.md", "results": out_dir / "episodes.jsonl"}
    text = report.markdown(model=model)
    if baselines:
        text += "\n" + compare_markdown([report, *baselines], model=model)
    paths["markdown"].write_text(text, encoding="utf-8")
    with paths["results"].open("w", encoding="utf-8") as fh:
        for rep, mode in ((report, "default"), *((b, "baseline") for b in baselines)):
            for r in rep.results:
                rec = {**asdict(r), "mode": mode, "planner": rep.config, "model": model}
                fh.write(json.dumps(rec) + "\n")
        for r in report.faithful:
            rec = {**asdict(r), "mode": "faithful", "planner": report.config, "model": model}
            fh.write(json.dumps(rec) + "\n")
    return paths
