"""The paper's ablation: random observation sets, one decision each, per planner variant.

For each task, ``n_obs`` observation sets are drawn (seeded): every type-correct atom of every
predicate over the problem's objects is True with probability 0.5, as in the paper. Each
planner configuration decides one action per set from the gold goal. The problem's objects (the
*observation space*) are chosen by ``space``:

* ``instruction`` (default, the paper's): the objects the augmentation extracts from the
  instruction with the LLM and matches to the room's objects (the same steps as ``ialp run``),
  plus the gold goal's own objects where they were missed (the goal is handed to the planner,
  so its objects come with it; how many were added is recorded);
* ``all``: every object of the room (harder: more actions, longer prompts);
* ``relevant``: the objects of the gold goal and the reference plan and their supports — drawn
  from the judge's data, kept for comparison with earlier figures only.

Every LLM configuration is read against three baselines decided on the same sets: ``uniform``
(a seeded random gate-passing action), ``heuristic`` (no LLM: ``stop`` when the gate offers it,
else the gate-passing action with the lowest h_add) and ``classical`` (the oracle). Measured:

* executable rate — the paper's measure: the chosen action can be executed in the set: its
  preconditions hold (``alert`` has none, so it always can) and it is ``stop`` only where the
  goal holds. An always-alerting planner scores 100% here, which is why the next two exist;
* optimal rate — over the sets where the goal is reachable, the chosen action is among the
  oracle's optimal next actions;
* optimal where the goal does not hold yet — the same over the solvable sets in which the goal
  is not already true: there ``stop`` is wrong and a real choice has to be made (with p = 0.5
  about half of the solvable sets already satisfy the goal, where the gate offers ``stop``);
* correct-alert rate — over the sets where the goal is unreachable, the planner alerted.

Every rate is reported with its n and a 95% Wilson interval.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import logging
import math
import os
import random
import statistics
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, replace
from importlib import resources
from pathlib import Path
from typing import Any

from ialp.augment.context import PlanningContext
from ialp.bench.stats import wilson
from ialp.errors import ConfigError, IalpError, UnknownNameError
from ialp.llm import Backend
from ialp.pddl.logic import atoms_of, holds
from ialp.pddl.model import GroundAction, State, TypedObject
from ialp.pddl.oracle import NextActions, Oracle
from ialp.pddl.semantics import semantics_for
from ialp.planner import (
    NULL_VARIANTS,
    ActionSelector,
    PlannerConfig,
    planner_config,
)
from ialp.planner.examples import worked_examples
from ialp.planner.heuristic import h_add
from ialp.tasks import Task, iter_tasks

__all__ = [
    "ABLATION_CONFIGS",
    "NULL_CONFIGS",
    "SPACES",
    "AblationRow",
    "Outcome",
    "OutcomeLog",
    "code_hash",
    "config_hash",
    "observation_sets",
    "observation_space",
    "read_outcomes",
    "run_ablation",
    "write_ablation",
]

SPACES = ("instruction", "all", "relevant")
#: The baselines decided beside every LLM configuration.
NULL_CONFIGS = ("uniform", "heuristic", "classical")

logger = logging.getLogger(__name__)


def _configs() -> dict[str, PlannerConfig]:
    paper = planner_config("paper")
    return {
        "uniform": replace(paper, variant="uniform"),
        "heuristic": replace(paper, variant="heuristic"),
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
        "llm": planner_config("llm"),
    }


#: Configurations of the ablation, by name. ``ialp run``'s default planner is ``heuristic``
#: (see :data:`ialp.planner.PRESETS`); ``llm`` is the preset of that name.
ABLATION_CONFIGS: dict[str, PlannerConfig] = _configs()


def observation_space(
    task: Task,
    space: str = "instruction",
    *,
    backend: Backend | None = None,
    matcher: Any = None,
    seed: int = 0,
) -> tuple[tuple[TypedObject, ...], dict[str, Any]]:
    """The problem's objects for ``task`` in observation space ``space`` (module docstring),
    and a record of how they were found."""
    if space not in SPACES:
        raise UnknownNameError("observation space", space, SPACES)
    if space == "all":
        return task.objects, {"space": "all"}
    if space == "relevant":
        return task.relevant_objects(), {"space": "relevant", "source": "judge's data"}
    if backend is None:
        raise ConfigError("the instruction observation space needs an LLM (object extraction)")
    from ialp.augment.objects import extract_objects, ground_objects, instruction_objects

    extraction = extract_objects(backend, task.instruction, seed=seed)
    names: list[str] = []
    if extraction.ok:
        roles = ground_objects(extraction, task.objects, matcher)
        names += [o.name for o in roles.objects]
    named, _ = instruction_objects(task.instruction, task.objects, matcher)
    names += [o.name for o in named]
    found = set(names)
    goal_names = {a for atom in atoms_of(task.goal) for a in atom.args}
    added = sorted(goal_names - found)
    keep = found | goal_names
    objects = tuple(o for o in task.objects if o.name in keep)
    return objects, {
        "space": "instruction",
        "extracted": extraction.text,
        "matched": sorted(found),
        "goal_objects_added": added,
    }


def observation_sets(
    task: Task, n: int, seed: int = 0, objects: Sequence[TypedObject] | None = None
) -> list[State]:
    """``n`` random states over ``objects`` (default: the task's relevant objects), every
    type-correct atom with distinct arguments True with probability 0.5."""
    objects = task.relevant_objects() if objects is None else tuple(objects)
    sem = semantics_for(task.domain, tuple(sorted(set(objects))))
    atoms = [a for a in sem.atoms_possible() if len(set(a.args)) == len(a.args)]
    atoms.sort()
    out = []
    for i in range(n):
        rng = random.Random(f"{seed}:{task.name}:{i}")
        out.append(State.of(a for a in atoms if rng.random() < 0.5))
    return out


def code_hash() -> str:
    """A hash of ialp's own source and data files: decisions made by other code differ."""
    h = hashlib.sha256()
    root = resources.files("ialp")
    files: list[tuple[str, bytes]] = []

    def walk(node: Any, prefix: str) -> None:
        for child in node.iterdir():
            name = f"{prefix}{child.name}"
            if child.is_dir():
                if child.name != "__pycache__":
                    walk(child, name + "/")
            elif child.name.endswith((".py", ".pddl", ".toml")):
                files.append((name, child.read_bytes()))

    walk(root, "")
    for name, data in sorted(files):
        h.update(name.encode() + b"\0" + data + b"\0")
    return h.hexdigest()[:16]


def config_hash(config: PlannerConfig, space: str) -> str:
    """A hash of everything that decides an outcome besides the code: the configuration's
    every field and the observation space."""
    text = json.dumps({**asdict(config), "space": space}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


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
    goal_holds: bool = False
    space: str = "relevant"


@dataclass(frozen=True)
class AblationRow:
    """One row of the table. Each rate is over its own n (``solvable``, ``open``,
    ``unsolvable``) and comes with a 95% Wilson interval (``*_ci``)."""

    config: str
    label: str
    task: str
    space: str
    n: int
    executable: float
    optimal: float | None
    optimal_open: float | None
    correct_alert: float | None
    solvable: int
    open: int
    unsolvable: int
    llm_calls: float
    seconds: float
    executable_ci: tuple[float, float] = (0.0, 1.0)
    optimal_ci: tuple[float, float] = (0.0, 1.0)
    optimal_open_ci: tuple[float, float] = (0.0, 1.0)
    correct_alert_ci: tuple[float, float] = (0.0, 1.0)


def _executable(
    task: Task, objects: Sequence[TypedObject], state: State, action: GroundAction
) -> bool:
    if action.name == "alert":
        return True
    if action.name == "stop":
        return holds(task.goal, state.atoms)
    sem = semantics_for(task.domain, tuple(sorted(set(objects))))
    try:
        return sem.is_applicable(state, action)
    except IalpError:  # an action over objects outside the problem
        return False


def _judge(task: Task, objects: Sequence[TypedObject], state: State) -> Any:
    """The oracle's optimal next actions: breadth-first search, and Fast Downward where the
    search space is too large for it (observation sets over all the room's objects)."""
    oracle = Oracle(task.domain, objects)
    sem = semantics_for(task.domain, tuple(sorted(set(objects))))
    if math.isinf(h_add(sem, state, task.goal)):  # relaxed-unreachable: unreachable
        return NextActions(frozenset({GroundAction("alert")}), None, 0.0)
    try:
        return oracle.optimal_next_actions(state, task.goal)
    except IalpError as e:
        if "gave up" not in str(e):
            raise
        fd = Oracle(task.domain, objects, engine="fast-downward")
        return fd.optimal_next_actions(state, task.goal)


def run_ablation(
    backend: Backend | None,
    *,
    configs: Sequence[str] | None = None,
    tasks: Sequence[str] | None = None,
    n_obs: int = 20,
    seed: int = 0,
    space: str = "instruction",
    matcher: Any = None,
    progress: Callable[[str, int], None] | None = None,
    done: Sequence[Outcome] = (),
    on_outcome: Callable[[Outcome], None] | None = None,
    spaces_out: dict[str, dict[str, Any]] | None = None,
) -> tuple[list[AblationRow], list[Outcome]]:
    """Run the ablation; ``progress(description, advance)`` is called after each decision.

    ``done`` holds outcomes of an earlier run with the same model, seed, space, code and
    configurations (see :class:`OutcomeLog`): their decisions are not made again, and the
    summary covers them and the new ones. ``on_outcome`` sees each new outcome as soon as it
    is decided. ``spaces_out`` receives each task's observation-space record.
    """
    names = list(configs or ABLATION_CONFIGS)
    for n in names:
        if n not in ABLATION_CONFIGS:
            raise UnknownNameError("ablation configuration", n, ABLATION_CONFIGS)
    if space not in SPACES:
        raise UnknownNameError("observation space", space, SPACES)
    task_list = iter_tasks(tasks)
    if space == "instruction" and matcher is None:
        from ialp.augment.embed import default_embedder
        from ialp.augment.matching import ObjectMatcher

        matcher = ObjectMatcher(default_embedder("minilm"))
    objects: dict[str, tuple[TypedObject, ...]] = {}
    for t in task_list:
        objs, record = observation_space(t, space, backend=backend, matcher=matcher, seed=seed)
        objects[t.name] = objs
        if spaces_out is not None:
            spaces_out[t.name] = {**record, "objects": [o.name for o in objs]}
    sets = {t.name: observation_sets(t, n_obs, seed, objects[t.name]) for t in task_list}
    judged = {t.name: [_judge(t, objects[t.name], s) for s in sets[t.name]] for t in task_list}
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
                backend if cfg.variant not in NULL_VARIANTS else None, cfg, examples=examples
            )
            for i in todo:
                state = sets[t.name][i]
                ctx = PlanningContext(
                    t.instruction, t.domain, objects[t.name], state, t.goal, "none yet"
                )
                d = sel.decide(ctx)
                nxt = judged[t.name][i]
                outcome = Outcome(
                    config=name,
                    task=t.name,
                    index=i,
                    action=str(d.action),
                    executable=_executable(t, objects[t.name], state, d.action),
                    solvable=nxt.solvable,
                    optimal=nxt.solvable and d.action in nxt.actions,
                    alert=d.alert,
                    llm_calls=d.llm_calls,
                    seconds=d.seconds,
                    rounds=d.rounds,
                    goal_holds=holds(t.goal, state.atoms),
                    space=space,
                )
                outcomes.append(outcome)
                if on_outcome:
                    on_outcome(outcome)
                if progress:
                    progress(f"{name} / {t.name}", 1)
    return summarize(outcomes), outcomes


class OutcomeLog:
    """``outcomes.jsonl`` written as decisions are made, so an interrupted run can resume.

    Each line carries what made the decision: the model, the seed, the observation space, a
    hash of the configuration's every field (:func:`config_hash`) and a hash of ialp's code
    (:func:`code_hash`). :meth:`load` refuses a file whose lines differ in any of these from
    this run, and says which: decisions made under other settings are not comparable.
    """

    def __init__(self, path: Path, *, model: str, seed: int, space: str = "instruction") -> None:
        self.path = path
        self.model = model
        self.seed = seed
        self.space = space
        self.code = code_hash()

    def _expected(self, config: str) -> dict[str, Any]:
        return {
            "model": self.model,
            "seed": self.seed,
            "space": self.space,
            "code_hash": self.code,
            "config_hash": config_hash(ABLATION_CONFIGS[config], self.space),
        }

    def load(self, n_obs: int) -> list[Outcome]:
        """Outcomes already in the file for observation sets ``0..n_obs-1``."""
        if not self.path.exists():
            return []
        out = []
        for lineno, rec, outcome in _records(self.path):
            want = self._expected(outcome.config)
            differ = [
                f"{k} {rec.get(k)!r} (this run: {v!r})" for k, v in want.items() if rec.get(k) != v
            ]
            if differ:
                what = "; ".join(differ)
                hint = (
                    " — ialp's code changed since, so its decisions are not comparable"
                    if any(d.startswith("code_hash") for d in differ)
                    else ""
                )
                raise IalpError(
                    f"{self.path}:{lineno} ({outcome.config}) was made with other settings: "
                    f"{what}{hint}. Use another --out, or drop --resume to start afresh"
                )
            if outcome.index < n_obs:
                out.append(outcome)
        return _first_per_set(out)

    def start(self, keep: Sequence[Outcome]) -> None:
        """Rewrite the file with ``keep`` only; later :meth:`append` calls add to it. Takes
        the file for this process (:func:`_hold`): a second run on the same folder is
        refused rather than appending beside this one."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        _hold(self.path)
        with self.path.open("w", encoding="utf-8") as fh:
            for o in keep:
                fh.write(self._line(o))

    def append(self, outcome: Outcome) -> None:
        with self.path.open("a", encoding="utf-8") as fh:
            fh.write(self._line(outcome))
            fh.flush()

    def _line(self, o: Outcome) -> str:
        return json.dumps({**asdict(o), **self._expected(o.config)}) + "\n"


_HELD: dict[str, Any] = {}  # outcomes files this process writes: their open lock files


def _hold(path: Path) -> None:
    """An exclusive advisory lock on ``path``'s ``.lock`` file, kept until the process ends
    (the system drops it then, even after a crash). Two runs resumed on one folder at once
    used to append the same decisions twice."""
    key = str(path.resolve())
    if key in _HELD:
        return
    try:
        import fcntl
    except ImportError:  # no advisory locks here (Windows): nothing is guarded
        return
    lock = path.with_name(path.name + ".lock")
    fh = lock.open("a+", encoding="utf-8")
    try:
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        fh.seek(0)
        pid = fh.read().strip() or "unknown"
        fh.close()
        raise IalpError(
            f"another run (process {pid}) is writing {path}: wait for it to end, or use "
            "another --out"
        ) from None
    fh.seek(0)
    fh.truncate()
    fh.write(str(os.getpid()))
    fh.flush()
    _HELD[key] = fh


def _records(path: Path) -> list[tuple[int, dict[str, Any], Outcome]]:
    """``(line number, raw record, outcome)`` of every line of an outcomes file."""
    fields = set(Outcome.__dataclass_fields__)
    out = []
    try:
        lines = Path(path).read_text(encoding="utf-8").splitlines()
    except OSError as e:
        raise IalpError(f"cannot read {path}: {e.strerror or e}") from None
    for lineno, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            rec = json.loads(line)
            outcome = Outcome(**{k: v for k, v in rec.items() if k in fields})
        except (json.JSONDecodeError, TypeError) as e:
            raise IalpError(f"{path}:{lineno}: not an ablation outcome ({e})") from e
        if outcome.config not in ABLATION_CONFIGS:
            raise IalpError(
                f"{path}:{lineno}: unknown configuration {outcome.config!r} "
                f"(known: {', '.join(ABLATION_CONFIGS)})"
            )
        out.append((lineno, rec, outcome))
    return out


def read_outcomes(path: Path) -> list[Outcome]:
    """Every outcome of an ``outcomes.jsonl`` file, whatever made it (for reporting only:
    nothing is merged or resumed, so no setting is checked), one per configuration, task and
    observation set."""
    return _first_per_set([o for _, _, o in _records(path)])


def _first_per_set(outcomes: Sequence[Outcome]) -> list[Outcome]:
    """The first outcome of each (configuration, task, set): two runs resumed on one folder at
    once append the same decisions twice, which must count once."""
    seen: set[tuple[str, str, int]] = set()
    out = []
    for o in outcomes:
        key = (o.config, o.task, o.index)
        if key not in seen:
            seen.add(key)
            out.append(o)
    if len(out) < len(outcomes):
        logger.warning("%d repeated decisions ignored", len(outcomes) - len(out))
    return out


def summarize(outcomes: Sequence[Outcome]) -> list[AblationRow]:
    rows = []
    configs = list(dict.fromkeys(o.config for o in outcomes))
    tasks = sorted({o.task for o in outcomes})
    keys = [(c, t) for c in configs for t in (*tasks, "all")]

    def rate(hits: Sequence[bool]) -> tuple[float | None, tuple[float, float]]:
        if not hits:
            return None, (0.0, 1.0)
        return sum(hits) / len(hits), wilson(sum(hits), len(hits))

    for config, task in keys:
        sel = [o for o in outcomes if o.config == config and (task == "all" or o.task == task)]
        if not sel:
            continue
        solv = [o for o in sel if o.solvable]
        open_ = [o for o in solv if not o.goal_holds]
        unsolv = [o for o in sel if not o.solvable]
        ex, ex_ci = rate([o.executable for o in sel])
        opt, opt_ci = rate([o.optimal for o in solv])
        oo, oo_ci = rate([o.optimal for o in open_])
        ca, ca_ci = rate([o.alert for o in unsolv])
        rows.append(
            AblationRow(
                config=config,
                label=ABLATION_CONFIGS[config].label(),
                task=task,
                space=sel[0].space,
                n=len(sel),
                executable=ex or 0.0,
                optimal=opt,
                optimal_open=oo,
                correct_alert=ca,
                solvable=len(solv),
                open=len(open_),
                unsolvable=len(unsolv),
                llm_calls=statistics.fmean(o.llm_calls for o in sel),
                seconds=statistics.median(o.seconds for o in sel),
                executable_ci=ex_ci,
                optimal_ci=opt_ci,
                optimal_open_ci=oo_ci,
                correct_alert_ci=ca_ci,
            )
        )
    return rows


def _pct(x: float | None) -> str:
    return "-" if x is None else f"{100 * x:.0f}%"


def _cell(x: float | None, n: int, ci: tuple[float, float]) -> str:
    if x is None:
        return "- (n=0)"
    return f"{100 * x:.0f}% ({100 * ci[0]:.0f}–{100 * ci[1]:.0f}) n={n}"


def markdown_table(rows: Sequence[AblationRow], *, model: str = "") -> str:
    head = (
        "| configuration | task | space | executable | optimal (solvable) | "
        "optimal (goal not yet true) | correct alert (unsolvable) | LLM calls | median s |\n"
        "|---|---|---|---|---|---|---|---|---|"
    )
    lines = [
        f"Ablation{f' ({model})' if model else ''}: rate (95% Wilson interval) n=decisions",
        "",
        head,
    ]
    for r in rows:
        lines.append(
            f"| {r.label} | {r.task} | {r.space} | {_cell(r.executable, r.n, r.executable_ci)} | "
            f"{_cell(r.optimal, r.solvable, r.optimal_ci)} | "
            f"{_cell(r.optimal_open, r.open, r.optimal_open_ci)} | "
            f"{_cell(r.correct_alert, r.unsolvable, r.correct_alert_ci)} | "
            f"{r.llm_calls:.2f} | {r.seconds:.2f} |"
        )
    return "\n".join(lines) + "\n"


def write_ablation(
    rows: Sequence[AblationRow],
    outcomes: Sequence[Outcome],
    out_dir: Path,
    *,
    model: str,
    seed: int = 0,
    space: str = "instruction",
    spaces: dict[str, dict[str, Any]] | None = None,
) -> dict[str, Path]:
    """Write ``ablation.md``, ``ablation.csv``, ``outcomes.jsonl``, ``ablation.png`` and
    ``spaces.json`` (the objects of each task's observation space and how they were found)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = {
        "markdown": out_dir / "ablation.md",
        "csv": out_dir / "ablation.csv",
        "outcomes": out_dir / "outcomes.jsonl",
        "plot": out_dir / "ablation.png",
        "spaces": out_dir / "spaces.json",
    }
    paths["spaces"].write_text(json.dumps(spaces or {}, indent=1), encoding="utf-8")
    paths["markdown"].write_text(markdown_table(rows, model=model), encoding="utf-8")
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=[*asdict(rows[0]).keys(), "model"])
    w.writeheader()
    for r in rows:
        w.writerow({**asdict(r), "model": model})
    paths["csv"].write_text(buf.getvalue(), encoding="utf-8")
    OutcomeLog(paths["outcomes"], model=model, seed=seed, space=space).start(outcomes)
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
        (axes[1], "optimal_open", "optimal action rate (goal not yet true)"),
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
