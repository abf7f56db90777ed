"""How well the goal is found from the instruction: ``ialp bench goals``.

Each item of ``bench/data/goals.toml`` is an instruction over the room of the five tasks and
the goal it asks for. For each goal method (:data:`ialp.augment.goal.GOAL_METHODS`) the real
augmentation runs on the symbolic world's first observation: the LLM extracts the objects, the
matcher grounds them, and the goal is generated (``generate``) or chosen by scoring
(``score``, ``score-pmi``). A goal is correct when it means the same as the gold goal: both
hold in exactly the same states (:func:`ialp.pddl.logic.equivalent`). An item may change the
scene's initial state (``init_add``/``init_remove``), so that closing, letting go and the like
can be asked for. The items are split into those anyone looked at while choosing a method
(``dev``) and those written beforehand and kept apart (``held-out``); the table reports both.
"""

from __future__ import annotations

import json
import statistics
import time
import tomllib
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, replace
from importlib import resources
from pathlib import Path

from ialp.augment.augmenter import AugmentConfig, Augmenter
from ialp.augment.goal import GOAL_METHODS
from ialp.errors import ConfigError, IalpError, UnknownNameError
from ialp.llm import Backend
from ialp.pddl.logic import Atom, Formula, equivalent, holds
from ialp.pddl.model import State
from ialp.pddl.text import parse_goal
from ialp.tasks import Task, get_task
from ialp.world.symbolic import SymbolicWorld

__all__ = [
    "GoalItem",
    "GoalOutcome",
    "load_goal_items",
    "markdown_table",
    "run_goal_bench",
    "write_goal_bench",
]

SPLITS = ("dev", "held-out")


@dataclass(frozen=True)
class GoalItem:
    split: str
    instruction: str
    goal: Formula
    init: State | None = None  # the scene's initial state changed by init_add / init_remove


@dataclass(frozen=True)
class GoalOutcome:
    method: str
    split: str
    instruction: str
    gold: str
    goal: str | None
    correct: bool
    llm_calls: int
    seconds: float
    error: str = ""


def load_goal_items(path: Path | None = None) -> tuple[Task, list[GoalItem]]:
    """The scene task and the items; every gold goal must parse over the scene's objects and
    must not hold in its initial state (an instruction asks for a change)."""
    if path is None:
        text = resources.files("ialp.bench").joinpath("data/goals.toml").read_text("utf-8")
        where = "goals.toml"
    else:
        try:
            text = Path(path).read_text(encoding="utf-8")
        except OSError as e:
            raise ConfigError(f"cannot read the goal items {path}: {e.strerror}") from e
        where = str(path)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"{where}: not valid TOML ({e})") from e
    scene = get_task(str(data.get("scene", "")))
    items = []

    def atoms(i: int, key: str, raw: dict) -> list[Atom]:
        values = raw.get(key, [])
        if not isinstance(values, list) or not all(isinstance(v, str) for v in values):
            raise ConfigError(f"{where}: item {i}: {key!r} must be a list of atoms as strings")
        out = []
        for v in values:
            try:
                f = parse_goal(v, scene.domain, scene.objects)
            except IalpError as e:
                raise ConfigError(f"{where}: item {i}: {key}: {e}") from e
            if not isinstance(f, Atom):
                raise ConfigError(f"{where}: item {i}: {key}: {v!r} is not a single atom")
            out.append(f)
        return out

    for i, raw in enumerate(data.get("item", []), 1):
        split = raw.get("split")
        if split not in SPLITS:
            raise ConfigError(f"{where}: item {i}: split {split!r}; accepted: {', '.join(SPLITS)}")
        instruction = raw.get("instruction")
        if not isinstance(instruction, str) or not instruction.strip():
            raise ConfigError(f"{where}: item {i}: 'instruction' must be a non-empty string")
        try:
            goal = parse_goal(str(raw.get("goal", "")), scene.domain, scene.objects)
        except IalpError as e:
            raise ConfigError(f"{where}: item {i}: goal: {e}") from e
        unknown = set(raw) - {"split", "instruction", "goal", "init_add", "init_remove"}
        if unknown:
            raise ConfigError(
                f"{where}: item {i}: unknown field(s) {', '.join(sorted(unknown))}; accepted: "
                "split, instruction, goal, init_add, init_remove"
            )
        add, remove = atoms(i, "init_add", raw), atoms(i, "init_remove", raw)
        init = None
        if add or remove:
            init = State.of((scene.init.atoms - set(remove)) | set(add))
        if holds(goal, (init or scene.init).atoms):
            raise ConfigError(f"{where}: item {i}: the goal {goal} already holds in the scene")
        items.append(GoalItem(split, instruction.strip(), goal, init))
    if not items:
        raise ConfigError(f"{where}: no [[item]] entries")
    dev = [it for it in items if it.split == "dev"]
    for it in items:
        if it.split == "held-out":
            same = next((d for d in dev if equivalent(d.goal, it.goal)), None)
            if same is not None:
                raise ConfigError(
                    f"{where}: held-out item {it.instruction!r} has the gold goal of the dev "
                    f"item {same.instruction!r}: a held-out goal must be new"
                )
    return scene, items


def run_goal_bench(
    backend: Backend,
    *,
    methods: Sequence[str] = GOAL_METHODS,
    items_path: Path | None = None,
    progress: Callable[[str], None] | None = None,
) -> list[GoalOutcome]:
    """Find the goal of every item with every method (``progress`` after each)."""
    for m in methods:
        if m not in GOAL_METHODS:
            raise UnknownNameError("goal method", m, GOAL_METHODS)
    from ialp.augment.embed import default_embedder
    from ialp.augment.matching import ObjectMatcher

    scene, items = load_goal_items(items_path)
    matcher = ObjectMatcher(default_embedder(AugmentConfig().matcher))  # loaded once
    out = []
    for method in methods:
        for item in items:
            task = replace(scene, instruction=item.instruction, goal=item.goal)
            if item.init is not None:
                task = replace(task, init=item.init)
            world = SymbolicWorld()
            obs = world.reset(task)
            aug = Augmenter(backend, scene.domain, AugmentConfig(goal=method), matcher=matcher)
            aug.reset(item.instruction, obs)
            t0 = time.perf_counter()
            built = aug.build(obs)
            seconds = time.perf_counter() - t0
            goal = aug.ep.goal
            correct = goal is not None and equivalent(goal, item.goal)
            out.append(
                GoalOutcome(
                    method=method,
                    split=item.split,
                    instruction=item.instruction,
                    gold=str(item.goal),
                    goal=None if goal is None else str(goal),
                    correct=correct,
                    llm_calls=built.usage.calls,
                    seconds=seconds,
                    error=aug.ep.goal_error,
                )
            )
            if progress:
                progress(method)
    return out


def markdown_table(outcomes: Sequence[GoalOutcome], *, model: str = "") -> str:
    lines = [
        f"Goal from the instruction{f' ({model})' if model else ''}",
        "",
        "| method | dev | held-out | all | LLM calls/item | median s/item |",
        "|---|---|---|---|---|---|",
    ]
    for method in dict.fromkeys(o.method for o in outcomes):
        sel = [o for o in outcomes if o.method == method]
        cells = []
        for split in (*SPLITS, None):
            part = [o for o in sel if split is None or o.split == split]
            ok = sum(o.correct for o in part)
            cells.append(f"{ok}/{len(part)} ({100 * ok / max(1, len(part)):.0f}%)")
        calls = statistics.fmean(o.llm_calls for o in sel)
        secs = statistics.median(o.seconds for o in sel)
        lines.append(f"| {method} | {' | '.join(cells)} | {calls:.1f} | {secs:.2f} |")
    return "\n".join(lines) + "\n"


def write_goal_bench(
    outcomes: Sequence[GoalOutcome], out_dir: Path, *, model: str
) -> dict[str, Path]:
    """``goals.md`` (the table) and ``goals.jsonl`` (every item's outcome)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = {"markdown": out_dir / "goals.md", "outcomes": out_dir / "goals.jsonl"}
    paths["markdown"].write_text(markdown_table(outcomes, model=model), encoding="utf-8")
    with paths["outcomes"].open("w", encoding="utf-8") as fh:
        for o in outcomes:
            fh.write(json.dumps({**asdict(o), "model": model}) + "\n")
    return paths
