"""The paper's ablation: random observation sets, one decision each, per planner variant.

For each task, ``n_obs`` observation sets are drawn (seeded): every type-correct atom of every
predicate over the task's own objects is True with probability 0.5, as in the paper. Each
planner configuration decides one action per set from the gold goal. Measured:

* executable rate — the paper's measure: the chosen action can be executed in the set: its
  preconditions hold (``alert`` has none, so it always can) and it is ``stop`` only where the
  goal holds. An always-alerting planner scores 100% here, which is why the next two exist;
* optimal rate — over the sets where the goal is reachable, the chosen action is among the
  oracle's optimal next actions;
* correct-alert rate — over the sets where the goal is unreachable, the planner alerted.
"""

from __future__ import annotations

import csv
import io
import json
import random
import statistics
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

from ialp.llm import Backend
from ialp.pddl.logic import holds
from ialp.pddl.model import GroundAction, State
from ialp.pddl.oracle import Oracle
from ialp.pddl.semantics import semantics_for
from ialp.planner.core import ActionSelector, PlannerConfig, PlanningContext, planner_config
from ialp.planner.examples import worked_examples
from ialp.tasks import Task, iter_tasks

__all__ = [
    "ABLATION_CONFIGS",
    "AblationRow",
    "Outcome",
    "OutcomeLog",
    "observation_sets",
    "run_ablation",
    "write_ablation",
]


def _configs() -> dict[str, PlannerConfig]:
    paper = planner_config("paper")
    from dataclasses import replace

    return {
        "ialp": paper,
        "no-feasibility": replace(paper, variant="no-feasibility"),
        "no-optimal-selection": replace(paper, variant="no-optimal-selection"),
        "classical": replace(paper, variant="classical"),
        "ialp+constrained": replace(paper, constrained=True),
        "ialp+exhaustive": replace(paper, selection="exhaustive"),
        "ialp+examples": replace(paper, examples=2),
        "ialp+saycan": replace(paper, score="saycan"),
        "ialp+constrained+examples+saycan": replace(
            paper, constrained=True, examples=2, score="saycan"
        ),
        "default": planner_config("default"),
    }


#: Configurations of the ablation, by name (``default`` is ``ialp run``'s default planner).
ABLATION_CONFIGS: dict[str, PlannerConfig] = _configs()


def observation_sets(task: Task, n: int, seed: int = 0) -> list[State]:
    """``n`` random states over the task's objects, every atom True with probability 0.5."""
    objects = task.relevant_objects()
    sem = semantics_for(task.domain, tuple(sorted(set(objects))))
    atoms = [a for a in sem.atoms_possible() if len(set(a.args)) == len(a.args)]
    atoms.sort()
    out = []
    for i in range(n):
        rng = random.Random(f"{seed}:{task.name}:{i}")
        out.append(State.of(a for a in atoms if rng.random() < 0.5))
    return out


@dataclass(frozen=True)
class Outcome:
    """One decision of one configuration on one observation set."""

    config: str
    task: str
    index: int
    action: str
    executable: bool
    solvable: bool
    optimal: bool
    alert: bool
    llm_calls: int
    seconds: float
    rounds: int


@dataclass(frozen=True)
class AblationRow:
    config: str
    label: str
    task: str
    n: int
    executable: float
    optimal: float | None
    correct_alert: float | None
    solvable: int
    llm_calls: float
    seconds: float


def _executable(task: Task, state: State, action: GroundAction) -> bool:
    if action.name == "alert":
        return True
    if action.name == "stop":
        return holds(task.goal, state.atoms)
    sem = semantics_for(task.domain, tuple(sorted(set(task.relevant_objects()))))
    return sem.is_applicable(state, action)


def run_ablation(
    backend: Backend | None,
    *,
    configs: Sequence[str] | None = None,
    tasks: Sequence[str] | None = None,
    n_obs: int = 20,
    seed: int = 0,
    progress: Callable[[str, int], None] | None = None,
    done: Sequence[Outcome] = (),
    on_outcome: Callable[[Outcome], None] | None = None,
) -> tuple[list[AblationRow], list[Outcome]]:
    """Run the ablation; ``progress(description, advance)`` is called after each decision.

    ``done`` holds outcomes of an earlier run with the same seed (see :class:`OutcomeLog`):
    their decisions are not made again, and the summary covers them and the new ones (so runs
    of different configurations can be merged). ``on_outcome`` sees each new outcome as soon as
    it is decided.
    """
    names = list(configs or ABLATION_CONFIGS)
    for n in names:
        if n not in ABLATION_CONFIGS:
            from ialp.errors import UnknownNameError

            raise UnknownNameError("ablation configuration", n, ABLATION_CONFIGS)
    task_list = iter_tasks(tasks)
    sets = {t.name: observation_sets(t, n_obs, seed) for t in task_list}
    judged = {}
    for t in task_list:
        oracle = Oracle(t.domain, t.relevant_objects())
        judged[t.name] = [oracle.optimal_next_actions(s, t.goal) for s in sets[t.name]]
    outcomes: list[Outcome] = list(done)
    known = {(o.config, o.task, o.index) for o in outcomes}
    for name in names:
        cfg = ABLATION_CONFIGS[name]
        for t in task_list:
            todo = [i for i in range(n_obs) if (name, t.name, i) not in known]
            if not todo:
                continue
            if progress and len(todo) < n_obs:
                progress(f"{name} / {t.name} (resumed)", n_obs - len(todo))
            examples = worked_examples(t.name, cfg.examples)
            sel = ActionSelector(
                backend if cfg.variant != "classical" else None, cfg, examples=examples
            )
            for i in todo:
                state = sets[t.name][i]
                ctx = PlanningContext(
                    t.instruction, t.domain, t.relevant_objects(), state, t.goal, "none yet"
                )
                d = sel.decide(ctx)
                nxt = judged[t.name][i]
                outcome = Outcome(
                    config=name,
                    task=t.name,
                    index=i,
                    action=str(d.action),
                    executable=_executable(t, state, d.action),
                    solvable=nxt.solvable,
                    optimal=nxt.solvable and d.action in nxt.actions,
                    alert=d.alert,
                    llm_calls=d.llm_calls,
                    seconds=d.seconds,
                    rounds=d.rounds,
                )
                outcomes.append(outcome)
                if on_outcome:
                    on_outcome(outcome)
                if progress:
                    progress(f"{name} / {t.name}", 1)
    return summarize(outcomes), outcomes


class OutcomeLog:
    """``outcomes.jsonl`` written as decisions are made, so an interrupted run can resume.

    Each line carries the model and seed it was made with; :meth:`load` refuses a file made
    with another model or seed, since its decisions would not be comparable.
    """

    def __init__(self, path: Path, *, model: str, seed: int) -> None:
        self.path = path
        self.model = model
        self.seed = seed

    def load(self, n_obs: int) -> list[Outcome]:
        """Outcomes already in the file for observation sets ``0..n_obs-1``."""
        from ialp.errors import IalpError

        if not self.path.exists():
            return []
        out = []
        fields = set(Outcome.__dataclass_fields__)
        for lineno, line in enumerate(self.path.read_text(encoding="utf-8").splitlines(), 1):
            if not line.strip():
                continue
            try:
                rec = json.loads(line)
                model, seed = rec.get("model"), rec.get("seed", 0)
                outcome = Outcome(**{k: v for k, v in rec.items() if k in fields})
            except (json.JSONDecodeError, TypeError) as e:
                raise IalpError(f"{self.path}:{lineno}: not an ablation outcome ({e})") from e
            if model != self.model or seed != self.seed:
                raise IalpError(
                    f"{self.path}:{lineno} was made with model {model!r} and seed {seed}; "
                    f"this run uses {self.model!r} and seed {self.seed}: use another --out "
                    "or the same model and seed"
                )
            if outcome.config not in ABLATION_CONFIGS:
                raise IalpError(
                    f"{self.path}:{lineno}: unknown configuration {outcome.config!r} "
                    f"(known: {', '.join(ABLATION_CONFIGS)})"
                )
            if outcome.index < n_obs:
                out.append(outcome)
        return out

    def start(self, keep: Sequence[Outcome]) -> None:
        """Rewrite the file with ``keep`` only; later :meth:`append` calls add to it."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self.path.open("w", encoding="utf-8") as fh:
            for o in keep:
                fh.write(self._line(o))

    def append(self, outcome: Outcome) -> None:
        with self.path.open("a", encoding="utf-8") as fh:
            fh.write(self._line(outcome))
            fh.flush()

    def _line(self, o: Outcome) -> str:
        return json.dumps({**asdict(o), "model": self.model, "seed": self.seed}) + "\n"


def summarize(outcomes: Sequence[Outcome]) -> list[AblationRow]:
    rows = []
    configs = list(dict.fromkeys(o.config for o in outcomes))
    tasks = sorted({o.task for o in outcomes})
    keys = [(c, t) for c in configs for t in (*tasks, "all")]
    for config, task in keys:
        sel = [o for o in outcomes if o.config == config and (task == "all" or o.task == task)]
        solv = [o for o in sel if o.solvable]
        unsolv = [o for o in sel if not o.solvable]
        rows.append(
            AblationRow(
                config=config,
                label=ABLATION_CONFIGS[config].label(),
                task=task,
                n=len(sel),
                executable=sum(o.executable for o in sel) / len(sel),
                optimal=(sum(o.optimal for o in solv) / len(solv)) if solv else None,
                correct_alert=(sum(o.alert for o in unsolv) / len(unsolv)) if unsolv else None,
                solvable=len(solv),
                llm_calls=statistics.fmean(o.llm_calls for o in sel),
                seconds=statistics.median(o.seconds for o in sel),
            )
        )
    return rows


def _pct(x: float | None) -> str:
    return "-" if x is None else f"{100 * x:.0f}%"


def markdown_table(rows: Sequence[AblationRow], *, model: str = "") -> str:
    head = (
        "| configuration | task | n | executable | optimal | correct alert | "
        "LLM calls | median s |\n|---|---|---|---|---|---|---|---|"
    )
    lines = [f"Ablation{f' ({model})' if model else ''}", "", head]
    for r in rows:
        lines.append(
            f"| {r.label} | {r.task} | {r.n} | {_pct(r.executable)} | {_pct(r.optimal)} | "
            f"{_pct(r.correct_alert)} | {r.llm_calls:.2f} | {r.seconds:.2f} |"
        )
    return "\n".join(lines) + "\n"


def write_ablation(
    rows: Sequence[AblationRow],
    outcomes: Sequence[Outcome],
    out_dir: Path,
    *,
    model: str,
    seed: int = 0,
) -> dict[str, Path]:
    """Write ``ablation.md``, ``ablation.csv``, ``outcomes.jsonl`` and ``ablation.png``."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = {
        "markdown": out_dir / "ablation.md",
        "csv": out_dir / "ablation.csv",
        "outcomes": out_dir / "outcomes.jsonl",
        "plot": out_dir / "ablation.png",
    }
    paths["markdown"].write_text(markdown_table(rows, model=model), encoding="utf-8")
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=[*asdict(rows[0]).keys(), "model"])
    w.writeheader()
    for r in rows:
        w.writerow({**asdict(r), "model": model})
    paths["csv"].write_text(buf.getvalue(), encoding="utf-8")
    OutcomeLog(paths["outcomes"], model=model, seed=seed).start(outcomes)
    plot_ablation(rows, paths["plot"], model=model)
    return paths


def plot_ablation(rows: Sequence[AblationRow], path: Path, *, model: str = "") -> None:
    """Grouped bars of the executable rate per task and configuration (the paper's figure)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    configs = list(dict.fromkeys(r.config for r in rows))
    tasks = [t for t in dict.fromkeys(r.task for r in rows) if t != "all"] + ["all"]
    by = {(r.config, r.task): r for r in rows}
    width = 0.8 / max(1, len(configs))
    fig, axes = plt.subplots(1, 2, figsize=(max(10, 1.6 * len(tasks) * 2), 4.2), sharey=True)
    for ax, metric, title in (
        (axes[0], "executable", "executable action rate (paper's measure)"),
        (axes[1], "optimal", "optimal action rate (reachable goals)"),
    ):
        for j, c in enumerate(configs):
            vals = []
            for t in tasks:
                r = by.get((c, t))
                v = getattr(r, metric) if r else None
                vals.append(0.0 if v is None else 100 * v)
            xs = [i + (j - (len(configs) - 1) / 2) * width for i in range(len(tasks))]
            ax.bar(xs, vals, width, label=ABLATION_CONFIGS[c].label())
        ax.set_xticks(range(len(tasks)))
        ax.set_xticklabels([t.replace("_", "\n") for t in tasks], fontsize=8)
        ax.set_title(title, fontsize=10)
        ax.set_ylim(0, 105)
        ax.grid(axis="y", alpha=0.3)
    axes[0].set_ylabel("% of observation sets")
    fig.suptitle(f"IALP ablation{f' — {model}' if model else ''}", fontsize=11)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=min(4, len(labels)), fontsize=7)
    fig.tight_layout(rect=(0, 0.12 + 0.03 * (len(labels) // 4), 1, 0.95))
    fig.savefig(path, dpi=120)
    plt.close(fig)
