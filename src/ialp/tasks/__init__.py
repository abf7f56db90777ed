"""Tasks: an instruction, the objects of a scene, the initial symbolic state and a gold goal.

A task is a TOML file (schema in ``docs/tasks.md``). The five tasks of the IALP paper ship
with ialp; users add their own by adding files (``ialp plan path/to/task.toml``) or by
registering a directory with :func:`register_task_dir`.
"""

from __future__ import annotations

import re
import tomllib
from collections.abc import Iterable
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from ialp.errors import IalpError, TaskError, UnknownNameError
from ialp.pddl import (
    Domain,
    Formula,
    GroundAction,
    State,
    TypedObject,
    load_domain,
    parse_action,
    parse_goal,
    room_domain,
)
from ialp.pddl.logic import Atom
from ialp.pddl.parser import parse_formula
from ialp.registry import Registry

__all__ = [
    "TASKS",
    "Task",
    "get_task",
    "iter_tasks",
    "load_task",
    "parse_task",
    "register_task_dir",
    "task_names",
]

_PDDL_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_\-]*")
_TOP = {"name", "title", "instruction", "domain", "summary", "scene", "objects", "state", "judge"}
_STATE = {"init"}
_JUDGE = {"goal", "reference_plan"}


@dataclass(frozen=True)
class Task:
    """A task: what the robot is told, what exists, how things start, and how it is judged."""

    name: str
    title: str
    instruction: str
    domain: Domain
    objects: tuple[TypedObject, ...]
    init: State
    goal: Formula
    reference_plan: tuple[GroundAction, ...] = ()
    summary: str = ""
    source: str = ""
    scene: str = ""  # the simulated world's scene (a name or a path); "" = the world's default

    def object_names(self) -> list[str]:
        return [o.name for o in self.objects]

    def relevant_objects(self) -> tuple[TypedObject, ...]:
        """The task's own objects: those the gold goal and the reference plan mention, and what
        they initially stand on or in (the paper box's wooden table)."""
        from ialp.pddl.logic import atoms_of

        names = {arg for atom in atoms_of(self.goal) for arg in atom.args}
        names |= {arg for action in self.reference_plan for arg in action.args}
        names |= {
            a.args[1] for a in self.init.atoms if a.predicate in ("on", "in") and a.args[0] in names
        }
        return tuple(o for o in self.objects if o.name in names)


def _fail(path: str, field: str, msg: str) -> TaskError:
    return TaskError(f"{path}: field '{field}': {msg}")


def _str(
    data: dict[str, Any], key: str, path: str, *, required: bool = True, label: str = ""
) -> str:
    field = label or key
    if key not in data:
        if required:
            raise _fail(path, field, "is missing (a string is required)")
        return ""
    v = data[key]
    if not isinstance(v, str) or (required and not v.strip()):
        raise _fail(path, field, f"must be a non-empty string, got {v!r}")
    return v.strip()


def _unknown_keys(data: dict[str, Any], allowed: set[str], path: str, where: str) -> None:
    from ialp.errors import did_you_mean

    for k in data:
        if k not in allowed:
            raise _fail(path, f"{where}{k}", f"is not a task field{did_you_mean(k, allowed)}")


def _domain(spec: str, base: Path | None, path: str) -> Domain:
    if spec.endswith(".pddl"):
        p = Path(spec)
        if not p.is_absolute() and base is not None:
            p = base / p
        try:
            return load_domain(p)
        except IalpError as e:
            raise _fail(path, "domain", str(e)) from None
    try:
        return room_domain(spec)
    except UnknownNameError as e:
        raise _fail(path, "domain", f"{e} (or give a path to a .pddl file)") from None


def parse_task(data: dict[str, Any], *, source: str, base: Path | None = None) -> Task:
    """Build a :class:`Task` from parsed TOML data, validating every field."""
    path = source
    _unknown_keys(data, _TOP, path, "")
    name = _str(data, "name", path)
    if not name.replace("_", "").replace("-", "").isalnum() or not name[0].isalpha():
        raise _fail(
            path, "name", f"{name!r} must be letters, digits, '_' or '-', starting with a letter"
        )
    instruction = _str(data, "instruction", path)
    title = _str(data, "title", path, required=False) or name.replace("_", " ").capitalize()
    domain = _domain(_str(data, "domain", path, required=False) or "room", base, path)

    objs = data.get("objects")
    if not isinstance(objs, dict) or not objs:
        raise _fail(path, "objects", 'must be a table of name = "type" entries')
    objects = []
    seen: set[str] = set()
    for oname, otype in objs.items():
        if not _PDDL_NAME.fullmatch(oname):
            raise _fail(
                path,
                f"objects.{oname}",
                "an object name must be a PDDL name: a letter, then letters, digits, _ or -",
            )
        if oname.lower() in seen:
            raise _fail(path, f"objects.{oname}", "is declared twice (names ignore case)")
        seen.add(oname.lower())
        if not isinstance(otype, str):
            raise _fail(path, f"objects.{oname}", f"type must be a string, got {otype!r}")
        if otype not in domain.all_types():
            from ialp.errors import did_you_mean

            raise _fail(
                path,
                f"objects.{oname}",
                f"unknown type {otype!r}{did_you_mean(otype, domain.all_types())}",
            )
        objects.append(TypedObject(oname.lower(), otype))
    objects_t = tuple(objects)

    state = data.get("state", {})
    if not isinstance(state, dict):
        raise _fail(path, "state", "must be a table with an 'init' list")
    _unknown_keys(state, _STATE, path, "state.")
    init_list = state.get("init", [])
    if not isinstance(init_list, list):
        raise _fail(path, "state.init", 'must be a list of atoms like "(on a b)"')
    atoms = []
    for i, text in enumerate(init_list):
        if not isinstance(text, str):
            raise _fail(path, f"state.init[{i}]", f"must be a string, got {text!r}")
        try:
            f = parse_formula(
                text, domain, objects_t, source=f"{path} state.init[{i}]", what="atom"
            )
        except IalpError as e:
            raise _fail(path, f"state.init[{i}]", str(e)) from None
        if not isinstance(f, Atom):
            raise _fail(path, f"state.init[{i}]", f"must be one positive atom, got {text!r}")
        atoms.append(f)

    judge = data.get("judge")
    if not isinstance(judge, dict):
        raise _fail(path, "judge", "is missing (a table with 'goal' is required)")
    _unknown_keys(judge, _JUDGE, path, "judge.")
    goal_text = _str(judge, "goal", path, label="judge.goal")
    try:
        goal = parse_goal(goal_text, domain, objects_t, source=f"{path} judge.goal")
    except IalpError as e:
        raise _fail(path, "judge.goal", str(e)) from None
    plan_list = judge.get("reference_plan", [])
    if not isinstance(plan_list, list):
        raise _fail(path, "judge.reference_plan", 'must be a list of actions like "(move box)"')
    plan = []
    for i, text in enumerate(plan_list):
        if not isinstance(text, str):
            raise _fail(path, f"judge.reference_plan[{i}]", f"must be a string, got {text!r}")
        try:
            plan.append(parse_action(text, domain, objects_t))
        except IalpError as e:
            raise _fail(path, f"judge.reference_plan[{i}]", str(e)) from None
    return Task(
        name=name,
        title=title,
        instruction=instruction,
        domain=domain,
        objects=objects_t,
        init=State.of(atoms),
        goal=goal,
        reference_plan=tuple(plan),
        summary=_str(data, "summary", path, required=False),
        scene=_str(data, "scene", path, required=False),
        source=source,
    )


def load_task(path: str | Path) -> Task:
    """Read and validate a task file."""
    p = Path(path)
    try:
        raw = p.read_bytes()
    except OSError as e:
        raise TaskError(f"cannot read task file {p}: {e.strerror or e}") from None
    try:
        data = tomllib.loads(raw.decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
        raise TaskError(f"{p}: not valid TOML: {e}") from None
    return parse_task(data, source=str(p), base=p.parent)


TASKS: Registry[Task] = Registry("task")


def register_task_dir(directory: str | Path | Any, *, replace: bool = False) -> list[str]:
    """Register every ``*.toml`` task in ``directory`` (loaded lazily, validated on use)."""
    folder = Path(directory) if isinstance(directory, str) else directory
    names = []
    for entry in sorted(folder.iterdir(), key=lambda e: e.name):
        if not entry.name.endswith(".toml"):
            continue
        name = entry.name[: -len(".toml")]
        TASKS.register(name, _loader(entry), summary=f"task file {entry.name}", replace=replace)
        names.append(name)
    return names


def _loader(entry: Any):
    cache: list[Task] = []

    def make() -> Task:
        if not cache:
            cache.append(load_task(Path(str(entry))))
        return cache[0]

    return make


register_task_dir(resources.files("ialp.tasks") / "data")


def task_names() -> list[str]:
    return TASKS.names()


def get_task(name_or_path: str | Path) -> Task:
    """A registered task by name, or a task file by path."""
    s = str(name_or_path)
    if s.endswith(".toml") or "/" in s:
        return load_task(s)
    return TASKS.make(s.replace("-", "_"))


def iter_tasks(names: Iterable[str] | None = None) -> list[Task]:
    return [get_task(n) for n in (names or task_names())]
