"""Scene files: a room as data (schema in ``docs/sim.md``).

A scene is a TOML file: the room's size, the robot and its start pose, and a list of
``[[object]]`` tables. Each object has a name, optionally its type in the domain (objects
without one are scenery: walls, clutter, the cabinet around a drawer), a description, a shape
built from boxes and cylinders (or a mesh file), a pose, a size, and optionally an
articulation (a drawer's slide joint, a door's hinge), the surfaces that take objects, and
where it starts (``on`` / ``in`` another object: the ``:init`` relations the scene implies).
Every mistake names the file, the object and the field, and says what is accepted.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from ialp.errors import ConfigError, UnknownNameError, did_you_mean
from ialp.pddl.logic import Atom

__all__ = [
    "SHAPES",
    "Articulation",
    "Scene",
    "SceneError",
    "SceneObject",
    "load_scene",
    "scene_names",
]

#: Shapes a scene object may have, with the size each takes (metres) and what it is made of.
SHAPES: Mapping[str, str] = {
    "box": "[x, y, z]: a free box (a paper box, a book)",
    "cylinder": "[diameter, diameter, height]: a free cylinder (a bucket, a can)",
    "bucket": "[diameter, diameter, height]: an open cylinder with a bail handle",
    "table": "[x, y, height]: a top slab on four legs; its top takes objects",
    "shelf": "[depth, width, height]: sides, back and `levels` boards; boards take objects",
    "cabinet": "[depth, width, height]: a carcass open at its front (+x) for a drawer",
    "drawer": "[depth, width, height]: a tray with a front panel and handle; slides along +x",
    "coat_stand": "[diameter, diameter, height]: a pole on a foot with a hook bar at the top",
    "door": "[thickness, width, height]: a panel with a handle, hinged at its -y edge",
    "person": "[diameter, diameter, height]: a standing person (static)",
    "wall": "[x, y, z]: a static box",
    "static_box": "[x, y, z]: a static box (clutter that does not move)",
    "mesh": "[sx, sy, sz] scale of `mesh`, a .stl/.obj file next to the scene",
}
_FREE = {"box", "cylinder", "bucket", "mesh"}
_OBJECT_KEYS = {
    "name",
    "type",
    "description",
    "shape",
    "pose",
    "size",
    "color",
    "on",
    "in",
    "articulation",
    "levels",
    "mesh",
    "static",
    "mass",
    "parent",
    "approach",
}
_TOP_KEYS = {"name", "description", "size", "robot", "object"}
_ROBOT_KEYS = {"model", "start"}


class SceneError(ConfigError):
    """A scene file that cannot be used; the message names the file and the field."""


@dataclass(frozen=True)
class Articulation:
    """A joint of a scene object: ``slide`` (drawers, metres) or ``hinge`` (doors, degrees
    in the file, radians here); ``initial`` is its position at reset, ``open_at`` the position
    from which it counts as open."""

    joint: str
    range: tuple[float, float]
    initial: float = 0.0
    open_at: float = 0.0


@dataclass(frozen=True)
class SceneObject:
    name: str
    shape: str
    size: tuple[float, float, float]
    pose: tuple[float, float, float, float]  # x, y, z (bottom), yaw (radians)
    type: str = ""
    description: str = ""
    color: tuple[float, float, float, float] = (0.6, 0.6, 0.6, 1.0)
    on: str = ""
    inside: str = ""
    parent: str = ""
    articulation: Articulation | None = None
    levels: tuple[float, ...] = ()
    mesh: str = ""
    mass: float = 0.3
    static: bool = False

    @property
    def free(self) -> bool:
        """A loose body under gravity (a free joint)."""
        return self.shape in _FREE and not self.static

    @property
    def takes_objects(self) -> bool:
        return self.shape in ("table", "shelf", "drawer", "coat_stand", "static_box")


@dataclass(frozen=True)
class Scene:
    name: str
    source: str
    size: tuple[float, float]
    robot: str
    start: tuple[float, float, float]  # x, y, yaw (radians)
    objects: tuple[SceneObject, ...]
    description: str = ""
    _index: dict[str, SceneObject] = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        self._index.update({o.name: o for o in self.objects})

    def object(self, name: str) -> SceneObject:
        if name not in self._index:
            raise UnknownNameError(f"object of scene {self.name}", name, self._index)
        return self._index[name]

    def typed(self) -> dict[str, str]:
        """Domain objects (name -> type): scenery is left out."""
        return {o.name: o.type for o in self.objects if o.type}

    def init_relations(self) -> tuple[Atom, ...]:
        """The ``(on X Y)`` / ``(in X Y)`` atoms the scene places its domain objects in
        (scenery such as the mug is left out)."""
        typed = self.typed()
        out = []
        for o in self.objects:
            if o.name not in typed or (o.on or o.inside) not in typed:
                continue
            if o.on:
                out.append(Atom("on", (o.name, o.on)))
            if o.inside:
                out.append(Atom("in", (o.name, o.inside)))
        return tuple(out)


def scene_names() -> list[str]:
    return sorted(
        p.stem
        for p in resources.files("ialp.sim").joinpath("scenes").iterdir()
        if p.name.endswith(".toml")
    )


def load_scene(name_or_path: str | Path) -> Scene:
    """A shipped scene by name (``room``) or a scene file by path."""
    p = Path(name_or_path)
    if p.suffix == ".toml" or p.exists():
        if not p.is_file():
            raise SceneError(f"scene file {p} does not exist")
        return parse_scene(p.read_text(), source=str(p), base=p.parent)
    names = scene_names()
    if str(name_or_path) not in names:
        raise UnknownNameError("scene", str(name_or_path), names)
    ref = resources.files("ialp.sim").joinpath("scenes", f"{name_or_path}.toml")
    return parse_scene(ref.read_text(), source=f"scene {name_or_path}", base=Path(str(ref)).parent)


def parse_scene(text: str, *, source: str = "<scene>", base: Path | None = None) -> Scene:
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise SceneError(f"{source}: not valid TOML: {e}") from None
    _keys(raw, _TOP_KEYS, source, "the top level")
    name = _str(raw, "name", source, "the top level", required=True)
    size = _floats(raw.get("size"), 2, source, "size", positive=True)
    robot = raw.get("robot", {})
    if not isinstance(robot, dict):
        raise SceneError(f"{source}: [robot] must be a table with {sorted(_ROBOT_KEYS)}")
    _keys(robot, _ROBOT_KEYS, source, "[robot]")
    model = robot.get("model", "tiago_dual")
    from ialp.sim.robot import ROBOTS

    if model not in ROBOTS:
        raise SceneError(
            f"{source}: [robot] model {model!r} is unknown; accepted: {', '.join(ROBOTS)}"
        )
    sx, sy, syaw = _floats(robot.get("start", [0, 0, 0]), 3, source, "[robot] start")
    objs_raw = raw.get("object", [])
    if not isinstance(objs_raw, list) or not objs_raw:
        raise SceneError(f"{source}: a scene needs at least one [[object]] table")
    objects: list[SceneObject] = []
    seen: set[str] = set()
    for i, o in enumerate(objs_raw):
        where = f"object #{i + 1}"
        if not isinstance(o, dict):
            raise SceneError(f"{source}: {where} must be a table")
        oname = _str(o, "name", source, where, required=True)
        where = f"object {oname!r}"
        if oname in seen:
            raise SceneError(f"{source}: {where} is defined twice")
        seen.add(oname)
        objects.append(_object(o, oname, source, where, base))
    names = {o.name for o in objects}
    for o in objects:
        for fld, ref in (("on", o.on), ("in", o.inside), ("parent", o.parent)):
            if ref and ref not in names:
                raise SceneError(
                    f"{source}: object {o.name!r} field {fld!r}: no object {ref!r}"
                    f"{did_you_mean(ref, names)}"
                )
        if o.on and o.inside:
            raise SceneError(f"{source}: object {o.name!r} has both 'on' and 'in'; give one")
        if (o.on or o.inside) and not o.free:
            raise SceneError(
                f"{source}: object {o.name!r} field 'on'/'in': only free shapes "
                f"({', '.join(sorted(_FREE))}) rest on or in another object"
            )
        support = o.on or o.inside
        if support and not objects_by(objects, support).takes_objects:
            raise SceneError(
                f"{source}: object {o.name!r} is on/in {support!r}, whose shape "
                f"{objects_by(objects, support).shape!r} takes no objects; accepted: "
                "table, shelf, drawer, coat_stand, static_box"
            )
        if o.shape == "drawer" and not o.parent:
            raise SceneError(f"{source}: object {o.name!r}: a drawer needs 'parent' (its cabinet)")
    return Scene(
        name,
        source,
        (size[0], size[1]),
        model,
        (sx, sy, math.radians(syaw)),
        tuple(objects),
        str(raw.get("description", "")),
    )


def objects_by(objects: list[SceneObject], name: str) -> SceneObject:
    return next(o for o in objects if o.name == name)


def _object(
    o: dict[str, Any], name: str, source: str, where: str, base: Path | None
) -> SceneObject:
    _keys(o, _OBJECT_KEYS, source, where)
    shape = _str(o, "shape", source, where, required=True)
    if shape not in SHAPES:
        raise SceneError(
            f"{source}: {where} field 'shape': {shape!r} is unknown{did_you_mean(shape, SHAPES)}"
        )
    size = _floats(o.get("size"), 3, source, f"{where} field 'size'", positive=True)
    pose_raw = o.get("pose")
    if isinstance(pose_raw, list) and len(pose_raw) == 3:
        pose_raw = [pose_raw[0], pose_raw[1], 0.0, pose_raw[2]]
    x, y, z, yaw = _floats(
        pose_raw, 4, source, f"{where} field 'pose' ([x, y, yaw] or [x, y, z, yaw])"
    )
    color = o.get("color", [0.6, 0.6, 0.6])
    c = _floats(
        color,
        len(color) if isinstance(color, list) and len(color) in (3, 4) else 3,
        source,
        f"{where} field 'color' ([r, g, b] or [r, g, b, a] in 0..1)",
    )
    if any(not 0 <= v <= 1 for v in c):
        raise SceneError(f"{source}: {where} field 'color': components must lie in 0..1")
    rgba = (*c, 1.0) if len(c) == 3 else c
    art = None
    if "articulation" in o:
        art = _articulation(o["articulation"], source, where)
    levels: tuple[float, ...] = ()
    if "levels" in o:
        if shape != "shelf":
            raise SceneError(f"{source}: {where} field 'levels': only a shelf has levels")
        lv = o["levels"]
        levels = _floats(
            lv, len(lv) if isinstance(lv, list) else 0, source, f"{where} field 'levels'"
        )
    mesh = ""
    if shape == "mesh":
        mesh = _str(o, "mesh", source, where, required=True)
        path = Path(mesh) if Path(mesh).is_absolute() or base is None else base / mesh
        if not path.is_file() or path.suffix.lower() not in (".stl", ".obj"):
            raise SceneError(f"{source}: {where} field 'mesh': {mesh!r} is not a .stl/.obj file")
        mesh = str(path)
    mass = o.get("mass", 0.3)
    if not isinstance(mass, int | float) or mass <= 0:
        raise SceneError(f"{source}: {where} field 'mass' must be a positive number (kg)")
    static = o.get("static", False)
    if not isinstance(static, bool):
        raise SceneError(f"{source}: {where} field 'static' must be true or false")
    typ = o.get("type", "")
    if not isinstance(typ, str):
        raise SceneError(f"{source}: {where} field 'type' must be a domain type name")
    return SceneObject(
        name=name,
        shape=shape,
        size=size,
        pose=(x, y, z, math.radians(yaw)),
        type=typ,
        description=str(o.get("description", "")),
        color=rgba,
        on=str(o.get("on", "")),
        inside=str(o.get("in", "")),
        parent=str(o.get("parent", "")),
        articulation=art,
        levels=levels,
        mesh=mesh,
        mass=float(mass),
        static=static,
    )


def _articulation(a: Any, source: str, where: str) -> Articulation:
    if not isinstance(a, dict):
        raise SceneError(f"{source}: {where} field 'articulation' must be a table")
    _keys(a, {"joint", "range", "initial", "open_at"}, source, f"{where} articulation")
    joint = a.get("joint")
    if joint not in ("slide", "hinge"):
        raise SceneError(
            f"{source}: {where} articulation field 'joint': {joint!r}; accepted: slide, hinge"
        )
    lo, hi = _floats(a.get("range"), 2, source, f"{where} articulation field 'range'")
    if lo >= hi:
        raise SceneError(f"{source}: {where} articulation field 'range': low must be below high")
    init = float(a.get("initial", lo))
    open_at = float(a.get("open_at", lo + 0.5 * (hi - lo)))
    if not lo <= init <= hi:
        raise SceneError(f"{source}: {where} articulation field 'initial' lies outside 'range'")
    conv = math.radians if joint == "hinge" else float
    return Articulation(joint, (conv(lo), conv(hi)), conv(init), conv(open_at))


def _keys(raw: Mapping[str, Any], accepted: set[str], source: str, where: str) -> None:
    for k in raw:
        if k not in accepted:
            raise SceneError(f"{source}: {where}: unknown field {k!r}{did_you_mean(k, accepted)}")


def _str(
    raw: Mapping[str, Any], key: str, source: str, where: str, *, required: bool = False
) -> str:
    v = raw.get(key)
    if v is None:
        if required:
            raise SceneError(f"{source}: {where} needs the field {key!r}")
        return ""
    if not isinstance(v, str) or not v:
        raise SceneError(f"{source}: {where} field {key!r} must be a non-empty string")
    return v


def _floats(v: Any, n: int, source: str, what: str, *, positive: bool = False) -> tuple[float, ...]:
    if (
        not isinstance(v, list)
        or len(v) != n
        or not all(isinstance(x, int | float) and not isinstance(x, bool) for x in v)
    ):
        raise SceneError(f"{source}: {what} must be a list of {n} numbers, got {v!r}")
    if positive and any(x <= 0 for x in v):
        raise SceneError(f"{source}: {what}: every number must be positive, got {v!r}")
    return tuple(float(x) for x in v)
