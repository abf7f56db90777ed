"""Scene files: the shipped room, and every mistake named with the file, the field and what is
accepted."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

from ialp.errors import IalpError, UnknownNameError
from ialp.pddl.logic import Atom
from ialp.sim.scene import SceneError, load_scene, parse_scene, scene_names
from ialp.tasks import iter_tasks

MINIMAL = """
name = "tiny"
size = [4.0, 4.0]
[robot]
start = [0, 0, 90]

[[object]]
name = "table"
type = "surface"
shape = "table"
pose = [1.0, 0.0, 0]
size = [0.6, 0.6, 0.75]

[[object]]
name = "cup"
type = "portable"
shape = "cylinder"
on = "table"
pose = [1.0, 0.1, 0]
size = [0.07, 0.07, 0.1]
"""


def test_the_room_is_shipped_and_holds_every_task_object():
    assert "room" in scene_names()
    room = load_scene("room")
    typed = room.typed()
    for task in iter_tasks(None):
        assert task.scene == "room"
        for o in task.objects:
            assert typed[o.name] == o.type, o.name
    # the :init relations the scene implies are the tasks' own
    implied = set(room.init_relations())
    for task in iter_tasks(None):
        told = {a for a in task.init.atoms if a.predicate in ("on", "in")}
        assert told == implied, task.name
    assert Atom("in", ("pill_box", "drawer")) in implied
    assert room.object("drawer").articulation.joint == "slide"
    assert room.object("door").articulation.joint == "hinge"
    assert math.isclose(room.object("door").articulation.range[1], math.pi / 2)


def test_a_minimal_scene_parses():
    s = parse_scene(MINIMAL, source="tiny.toml")
    assert s.robot == "tiago_dual"
    assert math.isclose(s.start[2], math.pi / 2)
    assert s.object("cup").on == "table" and s.object("cup").free
    assert s.init_relations() == (Atom("on", ("cup", "table")),)
    with pytest.raises(UnknownNameError, match="did you mean 'cup'"):
        s.object("cups")


def _bad(text: str, *patterns: str) -> str:
    with pytest.raises(SceneError) as e:
        parse_scene(text, source="bad.toml")
    msg = str(e.value)
    assert isinstance(e.value, IalpError)
    assert msg.startswith("bad.toml: "), msg
    for p in patterns:
        assert re.search(p, msg), (p, msg)
    return msg


@pytest.mark.parametrize(
    ("old", "new", "patterns"),
    [
        (
            'shape = "table"',
            'shape = "tabel"',
            [r"object 'table' field 'shape'", "did you mean 'table'"],
        ),
        ("size = [0.6, 0.6, 0.75]", "size = [0.6, 0.75]", [r"'size' must be a list of 3 numbers"]),
        ("size = [0.6, 0.6, 0.75]", "size = [0.6, -0.6, 0.75]", [r"every number must be positive"]),
        (
            'on = "table"',
            'on = "tabel"',
            [r"field 'on': no object 'tabel'", "did you mean 'table'"],
        ),
        (
            'type = "portable"',
            'type = "portable"\ncolour = [1, 0, 0]',
            [r"unknown field 'colour'", "did you mean 'color'"],
        ),
        ("pose = [1.0, 0.1, 0]", "pose = [1.0]", [r"field 'pose' \(\[x, y, yaw\]"]),
        (
            "[robot]",
            '[robot]\nmodel = "pr2"',
            [r"model 'pr2' is unknown; accepted: tiago_dual, tiago"],
        ),
        ('name = "cup"', 'name = "table"', [r"object 'table' is defined twice"]),
        (
            'shape = "cylinder"',
            'shape = "cylinder"\nstatic = "yes"',
            [r"'static' must be true or false"],
        ),
    ],
)
def test_malformed_scenes_name_the_field(old, new, patterns):
    assert old in MINIMAL
    _bad(MINIMAL.replace(old, new, 1), *patterns)


def test_more_scene_mistakes():
    _bad("name = [", "not valid TOML")
    _bad('name = "x"\nsize = [1, 1]\n', "at least one")
    on_static = MINIMAL.replace('shape = "table"', 'shape = "table"\non = "cup"', 1)
    _bad(on_static, "only free shapes")
    art = MINIMAL.replace(
        'shape = "table"', 'shape = "table"\narticulation = { joint = "ball", range = [0, 1] }', 1
    )
    _bad(art, r"articulation field 'joint': 'ball'; accepted: slide, hinge")
    drawer = MINIMAL.replace('shape = "table"', 'shape = "drawer"', 1)
    _bad(drawer, "a drawer needs 'parent'")
    mesh = MINIMAL.replace('shape = "cylinder"', 'shape = "mesh"\nmesh = "nope.stl"', 1)
    _bad(mesh, r"field 'mesh': 'nope.stl' is not a .stl/.obj file")


def test_scene_files_load_by_path_and_unknown_names_suggest(tmp_path: Path):
    p = tmp_path / "tiny.toml"
    p.write_text(MINIMAL)
    assert load_scene(p).name == "tiny"
    with pytest.raises(UnknownNameError, match="did you mean 'room'"):
        load_scene("rooom")
    with pytest.raises(SceneError, match="does not exist"):
        load_scene(tmp_path / "missing.toml")


def test_an_object_outside_its_support_fails_when_the_scene_is_built():
    from ialp.sim.build import build_scene

    off = MINIMAL.replace("pose = [1.0, 0.1, 0]", "pose = [3.0, 0.1, 0]")
    with pytest.raises(SceneError, match=r"'cup' is placed at \(3.0, 0.1\), outside every surface"):
        build_scene(parse_scene(off, source="off.toml"))
