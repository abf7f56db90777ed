"""``ialp report RUN_DIR``: the paper's figures and tables rebuilt from a run's outputs.

What is read (every file found anywhere under ``RUN_DIR``):

- ``outcomes.jsonl`` of ``ialp bench ablation``: grouped by model and observation space; where
  several files hold the same decision (configuration, task, observation set) the first in path
  order is kept (so a re-check run does not count twice);
- ``episodes.jsonl`` of ``ialp bench episodes``, and trace files (``ialp run``, or
  ``ialp bench episodes --traces``) whose episode no ``episodes.jsonl`` row names.

What is written to the output folder: for each figure a PNG and an SVG, and ``report.md``
with the figures and their tables:

- ``ablation-MODEL-SPACE``: per task and configuration, the optimal rate over the solvable
  sets and the executable rate, with 95% Wilson intervals;
- ``token-probs-MODEL``: per task, the summed token log-probability of every candidate at every
  step of the task's first traced episode whose candidates came from the LLM, the chosen one
  marked (the paper's token-probability figure);
- ``time-MODEL``: navigation / manipulation / planning seconds per task (mean per episode of
  the default planner; manipulation includes perception, as in ``ialp bench episodes``);
- ``episodes-MODEL``: success per planner with its interval;
- ``failures``: every failed episode in one category, by :func:`failure_category` (its rule is
  in its docstring and in ``docs/view.md``).
"""

from __future__ import annotations

import json
import re
from collections import defaultdict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ialp.errors import IalpError
from ialp.trace import read_trace
from ialp.view.episode import resolve_trace

__all__ = [
    "FAILURE_CATEGORIES",
    "EpisodeRecord",
    "Report",
    "collect_episodes",
    "failure_category",
    "make_report",
]

FAILURE_CATEGORIES = ("planning", "promptable predicates", "grounding", "skill")
_PROMPTABLE = frozenset({"on", "in", "holding", "opened"})
_GROUNDING = frozenset({"at", "find", "detected", "graspable", "reachable", "placeable"})
_PRED = re.compile(r"\(\s*(?:not\s*\(\s*)?([A-Za-z][\w-]*)")


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]+", "_", text).strip("_") or "unnamed"


def _short_model(model: str) -> str:
    return model.split(":", 1)[-1] if model else "-"


# --- episodes --------------------------------------------------------------------------------


@dataclass
class EpisodeRecord:
    """One episode, from an ``episodes.jsonl`` row or a trace's result line."""

    task: str
    success: bool
    goal_reached: bool
    ended_by: str
    steps: int
    planning_s: float
    durations: dict[str, float]
    failed_skills: int
    planner: str
    model: str
    mode: str
    source: str
    trace: Path | None = None
    #: from the trace, when there is one
    goal: str | None = None
    refused: list[str] = field(default_factory=list)
    flipped: int = 0
    candidates: list[tuple[int, list[tuple[float, bool, str]]]] = field(default_factory=list)


def _trace_details(rec: EpisodeRecord) -> None:
    """Fill the goal, refusals, flipped percepts and LLM candidates from the trace."""
    if rec.trace is None:
        return
    for line in read_trace(rec.trace):
        if line.get("kind") != "step":
            continue
        aug = line.get("augment") or {}
        if rec.goal is None and aug.get("goal"):
            rec.goal = str(aug["goal"])
        priv = line.get("privileged") or {}
        if priv.get("refused"):
            rec.refused.append(str(priv["refused"]))
        rec.flipped += len(priv.get("flipped_percepts") or [])
        dec = line.get("decision") or {}
        cands = []
        for c in dec.get("candidates") or []:
            lp = c.get("logprob")
            if c.get("origin") in ("sample", "score") and isinstance(lp, int | float):
                chosen = c.get("action") == dec.get("action") and c.get("verdict") == "ok"
                cands.append((float(lp), chosen, str(c.get("verdict", ""))))
        if cands:
            rec.candidates.append((int(line.get("step", 0)), cands))


def _from_row(row: Mapping[str, Any], source: str, trace: Path | None) -> EpisodeRecord:
    return EpisodeRecord(
        task=str(row.get("task", "")),
        success=bool(row.get("success", False)),
        goal_reached=bool(row.get("goal_reached", False)),
        ended_by=str(row.get("ended_by", "")),
        steps=int(row.get("steps") or 0),
        planning_s=float(row.get("planning_s") or 0.0),
        durations={k: float(v) for k, v in (row.get("durations") or {}).items()},
        failed_skills=int(row.get("failed_skills") or 0),
        planner=str(row.get("planner", "")),
        model=str(row.get("model", "")),
        mode=str(row.get("mode", "default")),
        source=source,
        trace=trace,
    )


def collect_episodes(run_dir: Path) -> list[EpisodeRecord]:
    """Every episode under ``run_dir`` (rows of ``episodes.jsonl``, then unnamed traces)."""
    out: list[EpisodeRecord] = []
    named: set[Path] = set()
    for ep in sorted(run_dir.rglob("episodes.jsonl")):
        for i, line in enumerate(ep.read_text(encoding="utf-8").splitlines(), 1):
            if not line.strip():
                continue
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                raise IalpError(f"{ep}:{i}: not a JSON line") from None
            trace = resolve_trace(str(row.get("trace") or ""), ep.parent)
            if trace is not None:
                named.add(trace.resolve())
            out.append(_from_row(row, str(ep.relative_to(run_dir)), trace))
    for p in sorted(run_dir.rglob("*.jsonl")):
        if p.name in ("episodes.jsonl", "outcomes.jsonl", "goals.jsonl") or p.resolve() in named:
            continue
        try:
            with p.open(encoding="utf-8") as fh:
                head = json.loads(fh.readline() or "{}")
        except (json.JSONDecodeError, UnicodeDecodeError):
            continue
        if not isinstance(head, dict) or head.get("kind") != "episode":
            continue
        result: dict[str, Any] = {}
        for rec in read_trace(p):
            if rec.get("kind") == "result":
                result = rec
        if not result:
            continue  # an interrupted episode has no outcome to count
        # a trace of `ialp bench episodes --traces` has no planner in its header: its
        # folder (traces/PLANNER/) names it
        planner = head.get("planner") or p.parent.name
        row = {**result, "planner": planner, "model": head.get("llm") or "-"}
        row["mode"] = "trace"
        out.append(_from_row(row, str(p.relative_to(run_dir)), p))
    for rec in out:
        _trace_details(rec)
    return out


def _goal_atoms(goal: str) -> frozenset[str]:
    text = " ".join(goal.split())
    if text.startswith("(and"):
        from ialp.view.episode import _children

        return frozenset(_children(text))
    return frozenset({text})


def failure_category(rec: EpisodeRecord) -> str | None:
    """The category of a failed episode (``None`` for a success). First rule that applies:

    1. **promptable predicates** — the goal the LLM read from the instruction (the trace's
       goal) is not the task's gold goal (compared atom by atom); without a trace: the episode
       ended by ``stop`` while the gold goal does not hold (the planner's own goal held in its
       believed state, so its goal or a relation it was told was wrong);
    2. **grounding** — the world refused an action because a grounding predicate
       (at find detected graspable reachable placeable) was false although the planner
       believed it, or percepts were flipped by noise (trace's ``privileged`` record);
    3. **promptable predicates** — the world refused an action over a promptable predicate
       (on in holding opened) the planner believed;
    4. **skill** — skills failed (``failed_skills`` > 0) and the episode ended by ``alert`` or
       the step limit;
    5. **planning** — everything else: the goal was right and nothing the planner believed was
       contradicted, yet it alerted, ran out of steps or stopped short.
    """
    if rec.success:
        return None
    if rec.goal is not None:
        from ialp.tasks import get_task

        try:
            gold = str(get_task(rec.task).goal)
        except IalpError:
            gold = None
        if gold is not None and _goal_atoms(rec.goal) != _goal_atoms(gold):
            return "promptable predicates"
    elif rec.ended_by == "stop":
        return "promptable predicates"
    preds = {m for r in rec.refused for m in _PRED.findall(r)}
    if preds & _GROUNDING or rec.flipped:
        return "grounding"
    if preds & _PROMPTABLE:
        return "promptable predicates"
    if rec.failed_skills and rec.ended_by in ("alert", "step-limit"):
        return "skill"
    return "planning"


# --- ablation --------------------------------------------------------------------------------


def _ablation_groups(run_dir: Path) -> dict[tuple[str, str], list[Any]]:
    from ialp.bench.ablation import Outcome

    keys = {f for f in Outcome.__dataclass_fields__}
    groups: dict[tuple[str, str], dict[tuple[str, str, int], Any]] = defaultdict(dict)
    for path in sorted(run_dir.rglob("outcomes.jsonl")):
        for i, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if not line.strip():
                continue
            try:
                rec = json.loads(line)
                o = Outcome(**{k: v for k, v in rec.items() if k in keys})
            except (json.JSONDecodeError, TypeError) as e:
                raise IalpError(f"{path}:{i}: not an ablation outcome ({e})") from None
            group = groups[(str(rec.get("model", "-")), o.space)]
            group.setdefault((o.config, o.task, o.index), o)
    return {k: list(v.values()) for k, v in groups.items()}


def _goal_rows(run_dir: Path) -> dict[str, list[dict[str, Any]]]:
    """The items of every ``goals.jsonl`` (``ialp bench goals``), per model."""
    out: dict[str, list[dict[str, Any]]] = defaultdict(list)
    for path in sorted(run_dir.rglob("goals.jsonl")):
        for i, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if not line.strip():
                continue
            try:
                rec = json.loads(line)
            except json.JSONDecodeError:
                raise IalpError(f"{path}:{i}: not a JSON line") from None
            if not isinstance(rec, dict) or "method" not in rec or "correct" not in rec:
                raise IalpError(f"{path}:{i}: not a goal benchmark item (method, correct)")
            out[str(rec.get("model", "-"))].append(rec)
    return dict(sorted(out.items()))


# --- figures ---------------------------------------------------------------------------------


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams["svg.hashsalt"] = "ialp"
    plt.rcParams["font.size"] = 9
    return plt


def _save(fig: Any, out: Path, name: str) -> list[Path]:
    png, svg = out / f"{name}.png", out / f"{name}.svg"
    fig.savefig(png, dpi=130, metadata={"Software": None})
    fig.savefig(svg, metadata={"Date": None, "Creator": None})
    _plt().close(fig)
    return [png, svg]


@dataclass
class Report:
    out: Path
    files: list[Path] = field(default_factory=list)
    sections: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    def figure(self, fig: Any, name: str, caption: str) -> None:
        self.files += _save(fig, self.out, name)
        self.sections.append(f"![{caption}]({name}.png)\n\n*{caption}* ([SVG]({name}.svg))\n")


def _ablation_figure(rep: Report, model: str, space: str, outcomes: Sequence[Any]) -> None:
    from ialp.bench.ablation import summarize

    rows = summarize(outcomes)
    configs = list(dict.fromkeys(r.config for r in rows))
    tasks = [*sorted({r.task for r in rows if r.task != "all"}), "all"]
    by = {(r.config, r.task): r for r in rows}
    plt = _plt()
    fig, axes = plt.subplots(2, 1, figsize=(11, 6.4), sharex=True)
    width = 0.8 / max(1, len(configs))
    cmap = plt.get_cmap("tab10")
    for ax, metric, title in (
        (axes[0], "optimal", "optimal next action (solvable sets)"),
        (axes[1], "executable", "executable"),
    ):
        for j, config in enumerate(configs):
            xs, ys, lo, hi = [], [], [], []
            for t_i, task in enumerate(tasks):
                r = by.get((config, task))
                value = None if r is None else getattr(r, metric)
                if value is None:
                    continue
                ci = getattr(r, f"{metric}_ci")
                xs.append(t_i + (j - (len(configs) - 1) / 2) * width)
                ys.append(100 * value)
                lo.append(max(0.0, 100 * (value - ci[0])))
                hi.append(max(0.0, 100 * (ci[1] - value)))
            ax.bar(xs, ys, width, color=cmap(j % 10), label=config)
            ax.errorbar(xs, ys, yerr=[lo, hi], fmt="none", ecolor="k", elinewidth=0.6, capsize=1.5)
        ax.set_ylim(0, 105)
        ax.set_ylabel("%")
        ax.set_title(title, fontsize=9, loc="left")
        ax.grid(axis="y", lw=0.3)
    axes[1].set_xticks(range(len(tasks)), tasks)
    axes[0].legend(fontsize=7, ncol=4, loc="lower left", bbox_to_anchor=(0, 1.12))
    n = len({(o.task, o.index) for o in outcomes})
    fig.suptitle(
        f"Ablation: {_short_model(model)}, {space} objects ({n} observation sets)", y=0.995
    )
    fig.tight_layout()
    rep.figure(
        fig,
        f"ablation-{_slug(_short_model(model))}-{space}",
        f"Ablation ({_short_model(model)}, {space} space): per task and configuration, "
        "bars with 95% Wilson intervals",
    )
    from ialp.bench.ablation import markdown_table

    rep.sections.append(markdown_table([r for r in rows if r.task == "all"], model=model))


def _token_figure(rep: Report, model: str, recs: Sequence[EpisodeRecord]) -> None:
    firsts: dict[str, EpisodeRecord] = {}
    for r in recs:
        if r.candidates and r.task not in firsts:
            firsts[r.task] = r
    if not firsts:
        return
    plt = _plt()
    tasks = sorted(firsts)
    fig, axes = plt.subplots(1, len(tasks), figsize=(3.0 * len(tasks) + 1, 3.2), squeeze=False)
    for ax, task in zip(axes[0], tasks, strict=True):
        rec = firsts[task]
        for step, cands in rec.candidates:
            for lp, chosen, verdict in cands:
                ax.plot(
                    step,
                    lp,
                    "*" if chosen else ("o" if verdict == "ok" else "x"),
                    color="tab:red" if chosen else ("tab:blue" if verdict == "ok" else "0.55"),
                    ms=9 if chosen else 5,
                    mfc="none" if not chosen and verdict == "ok" else None,
                )
        ax.set_title(task, fontsize=9)
        ax.set_xlabel("step")
        ax.grid(lw=0.3)
        ax.set_xticks(sorted({s for s, _ in rec.candidates}))
    axes[0][0].set_ylabel("summed token log-probability")
    from matplotlib.lines import Line2D

    handles = [
        Line2D([], [], marker="*", color="tab:red", ls="none", ms=9, label="chosen"),
        Line2D(
            [], [], marker="o", color="tab:blue", mfc="none", ls="none", label="passed the gate"
        ),
        Line2D([], [], marker="x", color="0.55", ls="none", label="refused by the gate"),
    ]
    fig.legend(handles=handles, loc="upper right", fontsize=7, ncol=3)
    fig.suptitle(f"Token probability of the candidates, {model}", x=0.02, ha="left")
    fig.tight_layout(rect=(0, 0, 1, 0.92))
    rep.figure(
        fig,
        f"token-probs-{_slug(model)}",
        f"Summed token log-probability of each candidate per step ({model}; "
        f"first traced episode of each task: {', '.join(firsts[t].source for t in tasks)})",
    )


def _time_table(rep: Report, model: str, recs: Sequence[EpisodeRecord]) -> None:
    # the run's own planner: the default mode of `ialp bench episodes` (its baselines are
    # not timed here), else the planner most traces in the folder have
    main = [r for r in recs if r.mode == "default"] or [r for r in recs if r.mode == "trace"]
    if not main:
        return
    planner = max(dict.fromkeys(r.planner for r in main), key=[r.planner for r in main].count)
    default = [r for r in main if r.planner == planner]
    tasks = sorted({r.task for r in default})
    cols: dict[str, list[float]] = {"navigation": [], "manipulation": [], "planning": []}
    for t in tasks:
        rs = [r for r in default if r.task == t]
        cols["navigation"].append(sum(r.durations.get("navigation", 0) for r in rs) / len(rs))
        cols["manipulation"].append(
            sum(r.durations.get("manipulation", 0) + r.durations.get("perception", 0) for r in rs)
            / len(rs)
        )
        cols["planning"].append(sum(r.planning_s for r in rs) / len(rs))
    lines = [
        f"Time per episode, seconds ({model}; planner {planner}; "
        f"{len(default)} episodes; navigation and manipulation are the world's skill durations, "
        "modelled in the symbolic world; manipulation includes perception; planning is measured):",
        "",
        "| | " + " | ".join(tasks) + " |",
        "|---|" + "---|" * len(tasks),
    ]
    for k, vs in cols.items():
        lines.append(f"| {k.capitalize()} | " + " | ".join(f"{v:.0f}" for v in vs) + " |")
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 3.2))
    bottom = [0.0] * len(tasks)
    for k, colour in zip(cols, ("tab:blue", "tab:orange", "tab:green"), strict=True):
        ax.bar(tasks, cols[k], bottom=bottom, color=colour, label=k)
        bottom = [b + v for b, v in zip(bottom, cols[k], strict=True)]
    ax.set_ylabel("seconds per episode")
    ax.legend(fontsize=8)
    ax.grid(axis="y", lw=0.3)
    ax.set_title(f"Time per task, {model}", fontsize=9, loc="left")
    fig.tight_layout()
    rep.figure(fig, f"time-{_slug(model)}", "Navigation, manipulation and planning time per task")
    rep.sections.append("\n".join(lines) + "\n")


def _goals_figure(rep: Report, model: str, items: Sequence[Mapping[str, Any]]) -> None:
    methods = list(dict.fromkeys(str(r["method"]) for r in items))
    splits = [*dict.fromkeys(str(r.get("split", "all")) for r in items), "all"]
    if splits == ["all", "all"]:
        splits = ["all"]
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7.5, 3.4))
    width = 0.8 / len(splits)
    lines = [
        f"Goal from the instruction ({_short_model(model)}; correct / items):",
        "",
        "| method | " + " | ".join(splits) + " |",
        "|---|" + "---|" * len(splits),
    ]
    for j, split in enumerate(splits):
        xs, ys, lo, hi = [], [], [], []
        for m_i, method in enumerate(methods):
            sel = [r for r in items if r["method"] == method and split in ("all", r.get("split"))]
            if not sel:
                continue
            k = sum(bool(r["correct"]) for r in sel)
            a, b = _wilson(k, len(sel))
            rate = k / len(sel)
            xs.append(m_i + (j - (len(splits) - 1) / 2) * width)
            ys.append(100 * rate)
            lo.append(max(0.0, 100 * (rate - a)))
            hi.append(max(0.0, 100 * (b - rate)))
        ax.bar(xs, ys, width, label=split)
        ax.errorbar(xs, ys, yerr=[lo, hi], fmt="none", ecolor="k", elinewidth=0.6, capsize=2)
    for method in methods:
        cells = []
        for split in splits:
            sel = [r for r in items if r["method"] == method and split in ("all", r.get("split"))]
            k = sum(bool(r["correct"]) for r in sel)
            cells.append(f"{k}/{len(sel)} ({100 * k / len(sel):.0f}%)" if sel else "-")
        lines.append(f"| {method} | " + " | ".join(cells) + " |")
    ax.set_xticks(range(len(methods)), methods)
    ax.set_ylim(0, 105)
    ax.set_ylabel("goals right (%), 95% Wilson interval")
    ax.legend(fontsize=8)
    ax.grid(axis="y", lw=0.3)
    ax.set_title(f"Goal from the instruction, {_short_model(model)}", fontsize=9, loc="left")
    fig.tight_layout()
    rep.figure(
        fig,
        f"goals-{_slug(_short_model(model))}",
        f"Goals read right from the instruction by method ({_short_model(model)})",
    )
    rep.sections.append("\n".join(lines) + "\n")


def _wilson(k: int, n: int) -> tuple[float, float]:
    from ialp.bench.stats import wilson

    return wilson(k, n)


def _episodes_figure(rep: Report, model: str, recs: Sequence[EpisodeRecord]) -> None:
    planners = list(dict.fromkeys(r.planner for r in recs))
    if not planners:
        return
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8, 0.45 * len(planners) + 1.2))
    lines = ["| planner | success | tasks that succeeded |", "|---|---|---|"]
    for i, p in enumerate(planners):
        rs = [r for r in recs if r.planner == p]
        k = sum(r.success for r in rs)
        lo, hi = _wilson(k, len(rs))
        rate = k / len(rs)
        ax.barh(i, 100 * rate, color="tab:green" if k else "0.7")
        ax.errorbar(
            100 * rate,
            i,
            xerr=[[max(0.0, 100 * (rate - lo))], [max(0.0, 100 * (hi - rate))]],
            fmt="none",
            ecolor="k",
            capsize=2,
        )
        ax.text(101, i, f"{k}/{len(rs)}", va="center", fontsize=8)
        won = sorted({r.task for r in rs if r.success})
        lines.append(
            f"| {p} | {k}/{len(rs)}: {100 * rate:.0f}% ({100 * lo:.0f}–{100 * hi:.0f}%) | "
            f"{', '.join(won) or '-'} |"
        )
    ax.set_yticks(range(len(planners)), [p if len(p) < 48 else p[:46] + "…" for p in planners])
    ax.invert_yaxis()
    ax.set_xlim(0, 112)
    ax.set_xlabel("episodes that succeeded (%), 95% Wilson interval")
    ax.set_title(f"Whole episodes, {model}", fontsize=9, loc="left")
    fig.tight_layout()
    rep.figure(fig, f"episodes-{_slug(model)}", f"Episode success by planner ({model})")
    rep.sections.append("\n".join(lines) + "\n")


def _failure_figure(rep: Report, runs: Mapping[str, Sequence[EpisodeRecord]]) -> None:
    """One bar per run and planner, split by :func:`failure_category`."""
    if not any(not r.success for recs in runs.values() for r in recs):
        return
    groups: dict[tuple[str, str], list[EpisodeRecord]] = defaultdict(list)
    for run, recs in runs.items():
        for r in recs:
            groups[(run, r.planner)].append(r)
    keys = list(groups)
    counts = {k: dict.fromkeys(FAILURE_CATEGORIES, 0) for k in keys}
    for k, recs in groups.items():
        for r in recs:
            cat = failure_category(r)
            if cat is not None:
                counts[k][cat] += 1
    plt = _plt()
    fig, ax = plt.subplots(figsize=(10, 0.55 * len(keys) + 1.6))
    left = [0] * len(keys)
    colours = ("tab:purple", "tab:orange", "tab:blue", "tab:red")
    for cat, colour in zip(FAILURE_CATEGORIES, colours, strict=True):
        vs = [counts[k][cat] for k in keys]
        ax.barh(range(len(keys)), vs, left=left, color=colour, label=cat)
        left = [a + b for a, b in zip(left, vs, strict=True)]
    for i, k in enumerate(keys):
        ax.text(left[i] + 0.1, i, f"{left[i]}/{len(groups[k])}", va="center", fontsize=7)

    def label(k: tuple[str, str]) -> str:
        planner = k[1] if len(k[1]) < 56 else k[1][:54] + "…"
        return f"{k[0]}\n{planner}"

    ax.set_xlim(0, max(left) * 1.12 + 0.5)
    ax.set_yticks(range(len(keys)), [label(k) for k in keys], fontsize=7)
    ax.invert_yaxis()
    ax.set_xlabel("failed episodes (of all the run's episodes of that planner)")
    ax.set_title("Failure breakdown (the rule: docs/view.md)", fontsize=9, loc="left")
    fig.legend(*ax.get_legend_handles_labels(), loc="lower center", ncol=4, fontsize=8)
    fig.tight_layout(rect=(0, 0.5 / (0.55 * len(keys) + 1.6), 1, 1))
    rep.figure(fig, "failures", "Failed episodes by category, per run and planner")
    lines = [
        "| run | planner | episodes | failed | " + " | ".join(FAILURE_CATEGORIES) + " |",
        "|---|---|---|---|" + "---|" * len(FAILURE_CATEGORIES),
    ]
    for k in keys:
        lines.append(
            f"| {k[0]} | {k[1]} | {len(groups[k])} | {sum(counts[k].values())} | "
            + " | ".join(str(counts[k][c]) for c in FAILURE_CATEGORIES)
            + " |"
        )
    failed = [r for recs in groups.values() for r in recs if not r.success]
    with_trace = sum(r.trace is not None for r in failed)
    lines.append(
        f"\n{len(failed)} failed episodes, {with_trace} with a trace. Without a trace the "
        "grounding rule cannot apply (its evidence is the trace's privileged record)."
    )
    rep.sections.append("\n".join(lines) + "\n")


def _by_run(recs: Iterable[EpisodeRecord], root: Path) -> dict[str, list[EpisodeRecord]]:
    """Episodes per benchmark run: the folder of their ``episodes.jsonl`` (or trace)."""
    out: dict[str, list[EpisodeRecord]] = defaultdict(list)
    for r in recs:
        folder = Path(r.source).parent.as_posix()
        out[root.resolve().name if folder == "." else folder].append(r)
    return dict(sorted(out.items()))


def make_report(run_dir: str | Path, out: str | Path | None = None) -> Report:
    """Read ``run_dir`` and write the figures and ``report.md`` to ``out``
    (default ``RUN_DIR/report``)."""
    root = Path(run_dir)
    if not root.is_dir():
        raise IalpError(f"no run folder {root}")
    dest = Path(out) if out is not None else root / "report"
    dest.mkdir(parents=True, exist_ok=True)
    rep = Report(dest)
    groups = _ablation_groups(root)
    episodes = collect_episodes(root)
    goals = _goal_rows(root)
    if not groups and not episodes and not goals:
        raise IalpError(
            f"{root} holds no benchmark output: no outcomes.jsonl (ialp bench ablation), "
            "no episodes.jsonl (ialp bench episodes), no goals.jsonl (ialp bench goals) and "
            "no trace (ialp run)"
        )
    rep.sections.append(f"# Report of `{root}`\n\nRegenerated by `ialp report {root}`.\n")
    if groups:
        rep.sections.append("## Ablation\n")
        for (model, space), outcomes in sorted(groups.items()):
            _ablation_figure(rep, model, space, outcomes)
    if goals:
        rep.sections.append("## Goal from the instruction\n")
        for model, items in goals.items():
            _goals_figure(rep, model, items)
    runs = _by_run(episodes, root)
    if episodes:
        rep.sections.append("## Whole episodes\n")
        for name, recs in runs.items():
            rep.sections.append(f"### `{name}`\n")
            _episodes_figure(rep, name, recs)
            _time_table(rep, name, recs)
        rep.sections.append("## Token probability of the candidates\n")
        drawn = 0
        for name, recs in runs.items():
            before = len(rep.files)
            _token_figure(rep, name, recs)
            drawn += len(rep.files) > before
        if not drawn:
            rep.sections.append(
                "No traced episode has candidates scored or sampled by the LLM (the default "
                "planner chooses without one): run `ialp bench episodes --planner llm --traces` "
                "or `ialp run TASK --planner llm` into this folder.\n"
            )
        rep.sections.append("## Failure breakdown\n")
        _failure_figure(rep, runs)
        rep.sections.append(
            "Each failed episode is put in the first category whose rule applies:\n\n"
            + "\n".join(
                line.strip()
                for line in (failure_category.__doc__ or "").split("\n")[2:]
                if line.strip()
            )
            + "\n"
        )
    md = dest / "report.md"
    md.write_text("\n".join(rep.sections), encoding="utf-8")
    rep.files.append(md)
    return rep
