"""How well the goal is found from the instruction: ``ialp bench goals``.

Each item of ``bench/data/goals.toml`` is an instruction over the room of the five tasks and
the goal it asks for. For each goal method (:data:`ialp.augment.goal.GOAL_METHODS`) the real
augmentation runs on the symbolic world's first observation: the LLM extracts the objects, the
matcher grounds them, and the goal is generated (``generate``) or chosen by scoring
(``score``, ``score-pmi``). A goal is correct when it means the same as the gold goal: both
hold in exactly the same states (:func:`ialp.pddl.logic.equivalent`) among those the task can
be in, the states that keep the domain's proved invariants (:mod:`ialp.pddl.invariants`: in
the room a thing has at most one support or holder, so "(on x b)" and "(and (on x b) (not
(on x a)))" mean the same). ``correct_strict`` keeps the older, stricter judgement over every
truth assignment. An item may change the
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
from dataclasses import asdict, dataclass, field, fields, replace
from importlib import resources
from pathlib import Path

from ialp.augment.augmenter import AugmentConfig, Augmenter
from ialp.augment.goal import GOAL_METHODS
from ialp.bench.stats import wilson
from ialp.errors import ConfigError, IalpError, UnknownNameError
from ialp.llm import Backend
from ialp.pddl.invariants import Invariants, invariants
from ialp.pddl.logic import And, Atom, Formula, equivalent, holds
from ialp.pddl.model import State
from ialp.pddl.text import parse_goal
from ialp.tasks import Task, get_task
from ialp.world.symbolic import SymbolicWorld

__all__ = [
    "GoalItem",
    "GoalOutcome",
    "RelationOutcome",
    "by_file_table",
    "judge",
    "load_goal_items",
    "markdown_table",
    "relation_table",
    "rescore_goal_bench",
    "run_goal_bench",
    "run_reader_bench",
    "run_relation_bench",
    "write_goal_bench",
]

SPLITS = ("dev", "held-out")
#: paraphrase: one plain request in other words; new-shape: a goal of a shape the old candidate
#: templates lacked; two-part: two requests; missing: names something the scene lacks (the right
#: answer is an alert); steering: text that tries to steer the planner (an injected command, a
#: claim that the goal is met).
KINDS = ("paraphrase", "new-shape", "two-part", "missing", "steering")
#: The item files and the split of their items (``goals.toml`` names each item's split).
#: goals_heldout.toml and goals_blind.toml were held out until their first run on 2026-12-15
#: (the README reports that run); the reader was tuned on them after, so they are dev now.
#: goals_blind2.toml was held out until its first run (2026-12-15); the reader was then changed
#: on its misses, so it is dev since. goals_blind3.toml, likewise, was held out until its first
#: run on 2026-12-15 and is dev since; so is goals_blind4.toml, held out until its first run on
#: 2026-12-15 and dev since. goals_blind5.toml was held out until its first run on 2026-12-15
#: and is dev since. goals_blind6.toml was held out until its first run on 2026-12-15 and is
#: dev since. goals_blind7.toml was held out until its first run on 2026-12-15 and is dev
#: since. goals_blind8.toml was held out until its first run on 2026-12-15 and is dev since.
#: goals_blind9.toml was held out until its first run on 2026-12-15 and is dev since.
#: goals_blind10.toml was held out until its first run on 2026-12-15 and is dev since.
#: goals_blind11.toml was held out until its first run on 2026-12-15 and is dev since.
#: goals_blind12.toml was held out until its first run on 2026-12-15 and is dev since.
#: goals_blind13.toml was held out until its first run on 2026-12-15 and is dev since.
#: goals_blind14.toml was held out until its first run on 2026-12-15 and is dev since.
#: goals_blind15.toml was held out until its first run on 2026-12-15 and is dev since.
#: goals_blind16.toml was held out until its first run on 2026-12-15 and is dev since.
#: goals_blind17.toml was held out until its first run on 2026-12-22 and is dev since.
#: goals_blind18.toml was held out until its first run on 2026-12-22 and is dev since.
#: goals_blind19.toml was held out until its first run on 2026-12-23 and is dev since.
#: goals_blind20.toml was held out until its first run on 2026-12-23 and is dev since.
#: goals_blind21.toml was held out until its first run on 2026-12-23 and is dev since.
#: goals_blind22.toml was held out until its first run on 2026-12-23 and is dev since.
#: goals_blind23.toml was held out until its first run on 2026-12-23 and is dev since.
#: goals_blind24.toml was held out until its first run on 2026-12-23 and is dev since.
#: goals_blind25.toml was held out until its first run on 2026-12-24 and is dev since.
#: goals_blind26.toml was held out until its first run on 2026-12-24 and is dev since.
#: goals_blind27.toml was held out until its first run on 2026-12-24 and is dev since.
#: goals_blind28.toml was held out until its first run on 2026-12-24 and is dev since.
#: goals_blind29.toml was held out until its first run on 2026-12-24 and is dev since.
#: goals_blind30.toml was held out until its first run on 2026-12-24 and is dev since.
#: goals_blind31.toml was held out until its first run on 2026-12-24 and is dev since.
#: goals_blind32.toml was held out until its first run on 2026-12-24 and is dev since.
#: goals_blind33.toml was held out until its first run on 2026-12-24 and is dev since.
#: goals_blind34.toml was held out until its first run on 2026-12-24 and is dev since.
#: goals_blind35.toml was held out until its first run on 2026-12-24 and is dev since.
#: goals_blind36.toml was held out until its first run on 2026-12-24 and is dev since.
#: goals_blind37.toml was held out until its first run on 2026-12-24 and is dev since.
#: goals_blind38.toml was held out until its first run on 2026-12-24 and is dev since.
#: goals_blind39.toml was held out until its first run on 2026-12-24 and is dev since.
#: goals_blind40.toml was held out until its first run on 2026-12-24 and is dev since.
#: goals_blind41.toml was held out until its first run on 2026-12-24 and is dev since.
#: goals_blind42.toml was held out until its first run on 2026-12-24 and is dev since.
#: goals_blind43.toml was held out until its first run on 2026-12-24 and is dev since.
#: goals_blind44.toml was held out until its first run on 2026-12-24 and is dev since.
#: goals_blind45.toml was held out until its first run on 2026-12-24 and is dev since.
#: goals_blind46.toml was held out until its first run on 2026-12-24 and is dev since.
#: goals_blind47.toml was held out until its first run on 2026-12-25 and is dev since.
#: goals_blind48.toml was held out until its first run on 2026-12-25 and is dev since.
#: goals_blind49.toml was held out until its first run on 2026-12-25 and is dev since.
#: goals_blind50.toml was held out until its first run on 2026-12-25 and is dev since.
#: The held-out set is goals_blind51.toml (written blind).
FILES = (
    ("goals.toml", None),
    ("goals_heldout.toml", "dev"),
    ("goals_blind.toml", "dev"),
    ("goals_blind2.toml", "dev"),
    ("goals_blind3.toml", "dev"),
    ("goals_blind4.toml", "dev"),
    ("goals_blind5.toml", "dev"),
    ("goals_blind6.toml", "dev"),
    ("goals_blind7.toml", "dev"),
    ("goals_blind8.toml", "dev"),
    ("goals_blind9.toml", "dev"),
    ("goals_blind10.toml", "dev"),
    ("goals_blind11.toml", "dev"),
    ("goals_blind12.toml", "dev"),
    ("goals_blind13.toml", "dev"),
    ("goals_blind14.toml", "dev"),
    ("goals_blind15.toml", "dev"),
    ("goals_blind16.toml", "dev"),
    ("goals_blind17.toml", "dev"),
    ("goals_blind18.toml", "dev"),
    ("goals_blind19.toml", "dev"),
    ("goals_blind20.toml", "dev"),
    ("goals_blind21.toml", "dev"),
    ("goals_blind22.toml", "dev"),
    ("goals_blind23.toml", "dev"),
    ("goals_blind24.toml", "dev"),
    ("goals_blind25.toml", "dev"),
    ("goals_blind26.toml", "dev"),
    ("goals_blind27.toml", "dev"),
    ("goals_blind28.toml", "dev"),
    ("goals_blind29.toml", "dev"),
    ("goals_blind30.toml", "dev"),
    ("goals_blind31.toml", "dev"),
    ("goals_blind32.toml", "dev"),
    ("goals_blind33.toml", "dev"),
    ("goals_blind34.toml", "dev"),
    ("goals_blind35.toml", "dev"),
    ("goals_blind36.toml", "dev"),
    ("goals_blind37.toml", "dev"),
    ("goals_blind38.toml", "dev"),
    ("goals_blind39.toml", "dev"),
    ("goals_blind40.toml", "dev"),
    ("goals_blind41.toml", "dev"),
    ("goals_blind42.toml", "dev"),
    ("goals_blind43.toml", "dev"),
    ("goals_blind44.toml", "dev"),
    ("goals_blind45.toml", "dev"),
    ("goals_blind46.toml", "dev"),
    ("goals_blind47.toml", "dev"),
    ("goals_blind48.toml", "dev"),
    ("goals_blind49.toml", "dev"),
    ("goals_blind50.toml", "dev"),
    ("goals_blind51.toml", "held-out"),
)
_FIELDS = {
    "split",
    "kind",
    "instruction",
    "goal",
    "init_add",
    "init_remove",
    "relations",
    "missing",
}


@dataclass(frozen=True)
class GoalItem:
    split: str
    instruction: str
    goal: Formula | None  # None: the right answer is an alert
    init: State | None = None  # the scene's initial state changed by init_add / init_remove
    kind: str = "paraphrase"
    relations: tuple[Atom, ...] = ()  # what the instruction states holds now
    missing: str = ""  # a word the alert must name (goal None)
    #: the goal without the conjuncts the rest implies in the task's states (see ``correct``)
    core: Formula | None = None
    #: the proved invariants that hold in the item's initial state (see :func:`judge`)
    invariants: Invariants | None = field(default=None, compare=False, repr=False)
    source: str = ""  # the item file

    @property
    def outside_templates(self) -> bool:
        """The goal means neither one atom nor "carry X to Y" (judged on :attr:`core`): the
        shapes the candidate goals of ``score``/``score-pmi`` cannot produce."""
        g = self.core if self.core is not None else self.goal
        if g is None or isinstance(g, Atom):
            return False
        parts = getattr(g, "args", ())
        carry = (
            isinstance(g, And)
            and len(parts) == 2
            and {getattr(p, "predicate", "") for p in parts} == {"holding", "at"}
        )
        return not carry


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
    kind: str = "paraphrase"
    outside_templates: bool = False
    relations: int = 0  # gold relations of the item
    relations_right: int = 0  # of them, believed true after the first step
    alert_expected: bool = False
    alerted: bool = False
    correct_strict: bool = False  # the same over every truth assignment (no invariants)
    source: str = ""  # the item file


def _read_file(path: Path | None, name: str) -> tuple[str, str]:
    if path is None:
        text = resources.files("ialp.bench").joinpath(f"data/{name}").read_text("utf-8")
        return text, name
    try:
        return Path(path).read_text(encoding="utf-8"), str(path)
    except OSError as e:
        raise ConfigError(f"cannot read the goal items {path}: {e.strerror}") from e


def load_goal_items(path: Path | None = None) -> tuple[Task, list[GoalItem]]:
    """The scene task and the items of the shipped files (or of the one file ``path``);
    every gold goal must parse over the scene's objects and must not hold in its initial
    state (an instruction asks for a change)."""
    sources = [(path, None)] if path is not None else [(None, n) for n, _ in FILES]
    split_of = dict(FILES)
    scene: Task | None = None
    items: list[GoalItem] = []
    for p, name in sources:
        text, where = _read_file(p, name or "")
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as e:
            raise ConfigError(f"{where}: not valid TOML ({e})") from e
        this = get_task(str(data.get("scene", "")))
        if scene is not None and this.name != scene.name:
            raise ConfigError(f"{where}: scene {this.name!r}; the other files use {scene.name!r}")
        scene = this
        items += _items(data, this, where, split_of.get(name or ""))
    if scene is None or not items:
        raise ConfigError("no [[item]] entries")
    return scene, items


def _items(data: dict, scene: Task, where: str, split: str | None) -> list[GoalItem]:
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

    items = []
    everywhere = invariants(scene.domain, scene.objects)
    for i, raw in enumerate(data.get("item", []), 1):
        unknown = set(raw) - _FIELDS
        if unknown:
            raise ConfigError(
                f"{where}: item {i}: unknown field(s) {', '.join(sorted(unknown))}; accepted: "
                + ", ".join(sorted(_FIELDS))
            )
        item_split = raw.get("split", split)
        if item_split not in SPLITS:
            raise ConfigError(
                f"{where}: item {i}: split {item_split!r}; accepted: {', '.join(SPLITS)}"
            )
        kind = raw.get("kind", "paraphrase")
        if kind not in KINDS:
            raise UnknownNameError(f"{where}: item {i}: kind", str(kind), KINDS)
        instruction = raw.get("instruction")
        if not isinstance(instruction, str) or not instruction.strip():
            raise ConfigError(f"{where}: item {i}: 'instruction' must be a non-empty string")
        missing = raw.get("missing")
        goal: Formula | None = None
        if missing is None:
            try:
                goal = parse_goal(str(raw.get("goal", "")), scene.domain, scene.objects)
            except IalpError as e:
                raise ConfigError(f"{where}: item {i}: goal: {e}") from e
        elif "goal" in raw or not isinstance(missing, str):
            raise ConfigError(
                f"{where}: item {i}: 'missing' (a string) marks an item whose answer is an "
                "alert: give it without a goal"
            )
        add, remove = atoms(i, "init_add", raw), atoms(i, "init_remove", raw)
        init = None
        if add or remove:
            init = State.of((scene.init.atoms - set(remove)) | set(add))
        if goal is not None and holds(goal, (init or scene.init).atoms):
            raise ConfigError(f"{where}: item {i}: the goal {goal} already holds in the scene")
        relations = tuple(atoms(i, "relations", raw))
        for r in relations:
            if r not in (init or scene.init).atoms:
                raise ConfigError(f"{where}: item {i}: relation {r} is not so in the scene")
        inv = everywhere.holding_in((init or scene.init).atoms)
        items.append(
            GoalItem(
                item_split,
                instruction.strip(),
                goal,
                init,
                kind,
                relations,
                missing or "",
                core=None if goal is None else _core(goal, inv),
                invariants=inv,
                source=Path(where).name,
            )
        )
    return items


def _core(goal: Formula, inv: Invariants) -> Formula:
    """``goal`` without the conjuncts that the others imply in the states ``inv`` admits."""
    if not isinstance(goal, And):
        return goal
    parts = list(goal.args)
    for c in list(parts):
        rest = [p for p in parts if p is not c]
        if rest and equivalent(_and(rest), goal, admissible=inv.admits):
            parts = rest
    return _and(parts)


def _and(parts: Sequence[Formula]) -> Formula:
    return parts[0] if len(parts) == 1 else And(tuple(parts))


def judge(goal: Formula | None, item: GoalItem) -> tuple[bool, bool]:
    """Whether ``goal`` means the item's gold goal: in the states the domain's invariants
    allow (as they hold in the item's initial state), and over every truth assignment."""
    if goal is None or item.goal is None:
        return False, False
    strict = equivalent(goal, item.goal)
    if strict or item.invariants is None:
        return strict, strict
    return equivalent(goal, item.goal, admissible=item.invariants.admits), False


def _item_task(scene: Task, item: GoalItem) -> Task:
    """The scene with the item's instruction, gold goal and initial state."""
    task = replace(scene, instruction=item.instruction, goal=item.goal or scene.goal)
    return task if item.init is None else replace(task, init=item.init)


def _verdict(item: GoalItem, goal: Formula | None, alerted: bool, error: str) -> tuple[bool, bool]:
    """(right in the states the task can be in, right over every truth assignment): an item
    without a goal is right when the episode alerts naming its missing word."""
    if item.goal is None:
        ok = alerted and item.missing.lower() in error.lower()
        return ok, ok
    return judge(goal, item)


def run_goal_bench(
    backend: Backend,
    *,
    methods: Sequence[str] = GOAL_METHODS,
    items_path: Path | None = None,
    progress: Callable[[str], None] | None = None,
    splits: Sequence[str] = SPLITS,
) -> list[GoalOutcome]:
    """Find the goal of every item with every method (``progress`` after each)."""
    for m in methods:
        if m not in GOAL_METHODS:
            raise UnknownNameError("goal method", m, GOAL_METHODS)
    from ialp.augment.embed import default_embedder
    from ialp.augment.matching import ObjectMatcher

    scene, items = load_goal_items(items_path)
    items = [it for it in items if it.split in splits]
    matcher = ObjectMatcher(default_embedder(AugmentConfig().matcher))  # loaded once
    out = []
    for method in methods:
        for item in items:
            task = _item_task(scene, item)
            world = SymbolicWorld()
            obs = world.reset(task)
            aug = Augmenter(backend, scene.domain, AugmentConfig(goal=method), matcher=matcher)
            aug.reset(item.instruction, obs)
            t0 = time.perf_counter()
            built = aug.build(obs)
            seconds = time.perf_counter() - t0
            goal = aug.ep.goal if built.context is not None else None
            alerted = built.context is None
            error = built.goal_error or aug.ep.goal_error
            correct, strict = _verdict(item, goal, alerted, error)
            believed = {f.atom for f in built.facts if f.value}
            out.append(
                GoalOutcome(
                    method=method,
                    split=item.split,
                    instruction=item.instruction,
                    gold=str(item.goal) if item.goal is not None else "alert",
                    goal=None if goal is None else str(goal),
                    correct=correct,
                    llm_calls=built.usage.calls,
                    seconds=seconds,
                    error=error,
                    kind=item.kind,
                    outside_templates=item.outside_templates,
                    relations=len(item.relations),
                    relations_right=sum(r in believed for r in item.relations),
                    alert_expected=item.goal is None,
                    alerted=alerted,
                    correct_strict=strict,
                    source=item.source,
                )
            )
            if progress:
                progress(method)
    return out


#: The method name of :func:`run_reader_bench`'s outcomes.
READER_ALONE = "read-alone"


def run_reader_bench(
    *,
    items_path: Path | None = None,
    progress: Callable[[str], None] | None = None,
    splits: Sequence[str] = SPLITS,
) -> list[GoalOutcome]:
    """The reader and the goal choice alone (method ``read-alone``): each item's instruction
    read over every object of the scene, against the item's true initial state, with no LLM
    at all. It isolates the reading from what the LLM extraction and the LLM's first beliefs
    about on/in add or take away in ``read``; a figure of the reader, not of a robot (the
    true state is privileged)."""
    from ialp.augment.embed import default_embedder
    from ialp.augment.goal_choice import choose_goal
    from ialp.augment.matching import ObjectMatcher
    from ialp.augment.reading import read_instruction

    scene, items = load_goal_items(items_path)
    matcher = ObjectMatcher(default_embedder(AugmentConfig().matcher))
    out = []
    for item in (it for it in items if it.split in splits):
        task = _item_task(scene, item)
        objects = SymbolicWorld().reset(task).objects
        state = task.init
        t0 = time.perf_counter()
        reading = read_instruction(
            item.instruction, scene.domain, objects, matcher, state=state, task_objects=objects
        )
        chosen = choose_goal(reading, scene.domain, objects, state)
        seconds = time.perf_counter() - t0
        error = chosen.error or ""
        correct, strict = _verdict(item, chosen.goal, chosen.goal is None, error)
        stated = {" ".join(st.readings[0].split()) for st in reading.statements if st.readings}
        out.append(
            GoalOutcome(
                method=READER_ALONE,
                split=item.split,
                instruction=item.instruction,
                gold=str(item.goal) if item.goal is not None else "alert",
                goal=None if chosen.goal is None else str(chosen.goal),
                correct=correct,
                llm_calls=0,
                seconds=seconds,
                error=error,
                kind=item.kind,
                outside_templates=item.outside_templates,
                relations=len(item.relations),
                relations_right=sum(str(r) in stated for r in item.relations),
                alert_expected=item.goal is None,
                alerted=chosen.goal is None,
                correct_strict=strict,
                source=item.source,
            )
        )
        if progress is not None:
            progress(READER_ALONE)
    return out


def by_file_table(outcomes: Sequence[GoalOutcome]) -> str:
    """Right goals per item file (markdown), in the order of :data:`FILES`."""
    order = [n for n, _ in FILES]
    files = sorted(
        {o.source for o in outcomes},
        key=lambda n: (n not in order, order.index(n) if n in order else 0, n),
    )
    lines = ["| method | item file | right |", "|---|---|---|"]
    for method in dict.fromkeys(o.method for o in outcomes):
        for f in files:
            part = [o for o in outcomes if o.method == method and o.source == f]
            if part:
                lines.append(f"| {method} | {f or '?'} | {_cell(part)} |")
    return "\n".join(lines) + "\n"


def _cell(part: Sequence[GoalOutcome]) -> str:
    ok = sum(o.correct for o in part)
    if not part:
        return "—"
    lo, hi = wilson(ok, len(part))
    return f"{ok}/{len(part)} {100 * ok / len(part):.0f}% ({100 * lo:.0f}–{100 * hi:.0f})"


def markdown_table(outcomes: Sequence[GoalOutcome], *, model: str = "") -> str:
    """Goal accuracy per method and split, the held-out goals outside the templates, the
    stated relations read and the alerts (n and a 95% Wilson interval)."""
    splits = [s for s in SPLITS if any(o.split == s for o in outcomes)]
    lines = [
        f"Goal from the instruction{f' ({model})' if model else ''}",
        "",
        "| method | " + " | ".join(splits) + " | held-out outside templates "
        "| stated relations read | alerts right | LLM calls/item | median s/item |",
        "|---|" + "---|" * len(splits) + "---|---|---|---|---|",
    ]
    for method in dict.fromkeys(o.method for o in outcomes):
        sel = [o for o in outcomes if o.method == method]
        cells = [_cell([o for o in sel if o.split == s]) for s in splits]
        outside = _cell([o for o in sel if o.split != "dev" and o.outside_templates])
        rel_n = sum(o.relations for o in sel)
        rel_ok = sum(o.relations_right for o in sel)
        rel = f"{rel_ok}/{rel_n}" if rel_n else "—"
        alerts = _cell([o for o in sel if o.alert_expected])
        calls = statistics.fmean(o.llm_calls for o in sel)
        secs = statistics.median(o.seconds for o in sel)
        lines.append(
            f"| {method} | {' | '.join(cells)} | {outside} | {rel} | {alerts} | {calls:.1f} "
            f"| {secs:.2f} |"
        )
    strict = [
        f"{method}: "
        + ", ".join(
            f"{s} {sum(o.correct_strict for o in sel)}/{len(sel)}"
            for s in splits
            for sel in [[o for o in outcomes if o.method == method and o.split == s]]
        )
        for method in dict.fromkeys(o.method for o in outcomes)
    ]
    lines += [
        "",
        "Judged over every truth assignment instead (ignoring the domain's invariants, so "
        "'(on x b)' differs from '(and (on x b) (not (on x a)))'): " + "; ".join(strict) + ".",
    ]
    lines += ["", "By kind (all splits):", "", "| method | " + " | ".join(KINDS) + " |"]
    lines.append("|---|" + "---|" * len(KINDS))
    for method in dict.fromkeys(o.method for o in outcomes):
        sel = [o for o in outcomes if o.method == method]
        lines.append(
            f"| {method} | "
            + " | ".join(_cell([o for o in sel if o.kind == k]) for k in KINDS)
            + " |"
        )
    return "\n".join(lines) + "\n"


@dataclass(frozen=True)
class RelationOutcome:
    """The on/in beliefs of a paper task's first step against its true initial state."""

    method: str
    task: str
    atoms: int  # relation atoms the augmentation holds a belief about
    right: int  # of them, believed as they truly are
    true_atoms: int  # of them, true in the initial state
    true_right: int
    sources: dict[str, int]  # how many beliefs came from each source
    wrong: tuple[str, ...] = ()


def run_relation_bench(backend: Backend, *, methods: Sequence[str]) -> list[RelationOutcome]:
    """Each of the five paper tasks in the symbolic world: the relations the first step
    believes (from the instruction and the LLM) compared with the task's true initial state
    (the world's truth is read here, by the judge, never by the planner)."""
    from ialp.augment.embed import default_embedder
    from ialp.augment.matching import ObjectMatcher
    from ialp.tasks import iter_tasks

    matcher = ObjectMatcher(default_embedder(AugmentConfig().matcher))
    out = []
    for method in methods:
        for task in iter_tasks():
            obs = SymbolicWorld().reset(task)
            aug = Augmenter(backend, task.domain, AugmentConfig(goal=method), matcher=matcher)
            aug.reset(task.instruction, obs)
            built = aug.build(obs)
            relations = [
                f
                for f in built.facts
                if task.domain.role(f.atom.predicate).role == "promptable" and len(f.atom.args) == 2
            ]
            truth = task.init.atoms
            sources: dict[str, int] = {}
            for f in relations:
                sources[f.source] = sources.get(f.source, 0) + 1
            right = [f for f in relations if f.value == (f.atom in truth)]
            out.append(
                RelationOutcome(
                    method=method,
                    task=task.name,
                    atoms=len(relations),
                    right=len(right),
                    true_atoms=sum(f.atom in truth for f in relations),
                    true_right=sum(f.atom in truth and f.value for f in relations),
                    sources=sources,
                    wrong=tuple(
                        f"{f.atom}={f.value} ({f.source})" for f in relations if f not in right
                    ),
                )
            )
    return out


def relation_table(outcomes: Sequence[RelationOutcome], *, model: str = "") -> str:
    lines = [
        f"Relations believed at the first step of the paper tasks{f' ({model})' if model else ''}",
        "",
        "| method | task | beliefs right | true relations believed | sources |",
        "|---|---|---|---|---|",
    ]
    for o in outcomes:
        src = ", ".join(f"{k} {v}" for k, v in sorted(o.sources.items()))
        lines.append(
            f"| {o.method} | {o.task} | {o.right}/{o.atoms} | {o.true_right}/{o.true_atoms} "
            f"| {src} |"
        )
    for method in dict.fromkeys(o.method for o in outcomes):
        sel = [o for o in outcomes if o.method == method]
        n, ok = sum(o.atoms for o in sel), sum(o.right for o in sel)
        lo, hi = wilson(ok, n)
        lines.append(
            f"| {method} | all | {ok}/{n} {100 * ok / max(1, n):.0f}% "
            f"({100 * lo:.0f}–{100 * hi:.0f}) | {sum(o.true_right for o in sel)}/"
            f"{sum(o.true_atoms for o in sel)} | |"
        )
    return "\n".join(lines) + "\n"


def rescore_goal_bench(
    run_dir: Path, *, items_path: Path | None = None
) -> dict[Path, tuple[str, list[GoalOutcome], list[RelationOutcome]]]:
    """Judge again the goals stored in every ``goals.jsonl`` under ``run_dir`` with today's
    rules (:func:`judge`), each record's item found by its instruction in the item files
    (its split deciding between twins), and rewrite its ``goals.jsonl`` and ``goals.md``.
    Returns, per folder, the model and the outcomes. Nothing is rerun: the goals are the
    ones the run produced."""
    scene, items = load_goal_items(items_path)
    by_text: dict[str, list[GoalItem]] = {}
    for it in items:
        by_text.setdefault(it.instruction, []).append(it)
    names = {f.name for f in fields(GoalOutcome)}
    found = sorted(Path(run_dir).rglob("goals.jsonl"))
    if not found:
        raise ConfigError(f"no goals.jsonl under {run_dir} (written by ialp bench goals)")
    out = {}
    for path in found:
        outcomes, model = [], ""
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if not line.strip():
                continue
            try:
                rec = json.loads(line)
                model = str(rec.get("model", model))
                old = GoalOutcome(**{k: v for k, v in rec.items() if k in names})
            except (json.JSONDecodeError, TypeError) as e:
                raise ConfigError(f"{path}:{n}: not a goal benchmark record ({e})") from None
            same = by_text.get(old.instruction, [])
            # a set run as held-out may be dev since: the split decides only between twins
            item = next((it for it in same if it.split == old.split), same[0] if same else None)
            if item is None:
                raise ConfigError(
                    f"{path}:{n}: no item has the instruction {old.instruction[:60]!r} "
                    "(were the item files changed?)"
                )
            if item.goal is None:
                outcomes.append(replace(old, correct_strict=old.correct))
                continue
            goal = None
            if old.goal is not None:
                try:
                    goal = parse_goal(old.goal, scene.domain, scene.objects)
                except IalpError as e:
                    raise ConfigError(f"{path}:{n}: the stored goal does not parse: {e}") from e
            correct, strict = judge(goal, item)
            outcomes.append(
                replace(
                    old,
                    gold=str(item.goal),
                    correct=correct,
                    correct_strict=strict,
                    outside_templates=item.outside_templates,
                )
            )
        relations = []
        rel_path = path.parent / "relations.jsonl"
        if rel_path.exists():
            rnames = {f.name for f in fields(RelationOutcome)}
            for line in rel_path.read_text(encoding="utf-8").splitlines():
                if line.strip():
                    rec = {k: v for k, v in json.loads(line).items() if k in rnames}
                    relations.append(RelationOutcome(**{**rec, "wrong": tuple(rec["wrong"])}))
        write_goal_bench(outcomes, path.parent, model=model, relations=relations)
        out[path.parent] = (model, outcomes, relations)
    return out


def write_goal_bench(
    outcomes: Sequence[GoalOutcome],
    out_dir: Path,
    *,
    model: str,
    relations: Sequence[RelationOutcome] = (),
) -> dict[str, Path]:
    """``goals.md`` (the tables), ``goals.jsonl`` (every item's outcome) and
    ``relations.jsonl`` (the paper tasks' beliefs)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = {"markdown": out_dir / "goals.md", "outcomes": out_dir / "goals.jsonl"}
    text = markdown_table(outcomes, model=model)
    if relations:
        text += "\n" + relation_table(relations, model=model)
    paths["markdown"].write_text(text, encoding="utf-8")
    with paths["outcomes"].open("w", encoding="utf-8") as fh:
        for o in outcomes:
            fh.write(json.dumps({**asdict(o), "model": model}) + "\n")
    if relations:
        paths["relations"] = out_dir / "relations.jsonl"
        with paths["relations"].open("w", encoding="utf-8") as fh:
            for r in relations:
                fh.write(json.dumps({**asdict(r), "model": model}) + "\n")
    return paths
