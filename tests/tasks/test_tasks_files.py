"""Task files: the five built-in tasks load; malformed files fail with the file, the field and
what is accepted."""

from __future__ import annotations

import re
import textwrap
from importlib import resources
from pathlib import Path

import pytest

from ialp.errors import IalpError, TaskError, UnknownNameError
from ialp.pddl import Atom, GroundAction, TypedObject, parse_problem, room_domain, write_problem
from ialp.tasks import TASKS, Task, get_task, iter_tasks, load_task, register_task_dir, task_names

BUILT_IN = ("insert_book", "lift_bucket", "place_box", "take_jacket", "take_pillbox")
INSTRUCTIONS = {
    "place_box": "Pick the paper box on the wooden table and place it on the black table.",
    "take_jacket": "Take the blue jacket on the cloth hanger to the door.",
    "take_pillbox": "Take the pill box in the drawer to me.",
    "insert_book": "Take the book from the black table and put it on the bookshelf.",
    "lift_bucket": "Lift the blue bucket to the white table.",
}
BASE = (resources.files("ialp.tasks") / "data" / "place_box.toml").read_text(encoding="utf-8")


def write(tmp_path: Path, text: str, name: str = "task.toml") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def fails(tmp_path: Path, text: str, field: str | None, *patterns: str) -> str:
    """Load ``text`` as a task file: it must fail naming the file, ``field`` and ``patterns``."""
    path = write(tmp_path, text)
    with pytest.raises(TaskError) as e:
        load_task(path)
    msg = str(e.value)
    assert isinstance(e.value, IalpError)
    assert msg.startswith(f"{path}: "), msg
    if field is not None:
        assert f"field '{field}'" in msg, msg
    for pat in patterns:
        assert re.search(pat, msg), (pat, msg)
    return msg


# --- the built-in tasks -----------------------------------------------------------------------


def test_the_five_tasks_of_the_paper_are_registered():
    assert sorted(task_names()) == sorted(BUILT_IN)
    assert [t.name for t in iter_tasks()] == task_names()


@pytest.mark.parametrize("name", BUILT_IN)
def test_every_built_in_task_loads(name):
    t = get_task(name)
    assert isinstance(t, Task) and t.name == name
    assert t.instruction == INSTRUCTIONS[name]
    assert t.domain == room_domain()
    assert t.title and t.summary
    assert t.source.endswith(f"{name}.toml")
    assert len(t.objects) == 14 and len({o.name for o in t.objects}) == 14
    assert all(a.predicate in t.domain.predicates for a in t.init.atoms)
    assert t.reference_plan and t.reference_plan[-1] == GroundAction("stop")
    assert get_task(name) is t  # loaded once
    assert get_task(name.replace("_", "-")) is t
    assert get_task(t.source).name == name  # by path as well


def test_a_task_problem_written_from_a_task_parses_back(tmp_path):
    for t in iter_tasks():
        text = write_problem(t.domain, t.objects, t.init, t.goal, name=t.name)
        p = parse_problem(text, t.domain)
        assert p.init == t.init and p.goal == t.goal


def test_an_unknown_task_name_says_what_exists():
    with pytest.raises(
        UnknownNameError, match=r"unknown task 'place_bx'; did you mean 'place_box'"
    ):
        get_task("place_bx")


# --- malformed files --------------------------------------------------------------------------


def test_missing_instruction(tmp_path):
    text = re.sub(r"^instruction = .*\n", "", BASE, flags=re.M)
    fails(tmp_path, text, "instruction", r"is missing \(a string is required\)")
    fails(tmp_path, BASE.replace('instruction = "Pick', 'instruction = "  "\nx = "Pick'), None)
    fails(
        tmp_path,
        re.sub(r"^instruction = .*$", 'instruction = "  "', BASE, flags=re.M),
        "instruction",
        r"must be a non-empty string",
    )
    fails(
        tmp_path,
        re.sub(r"^instruction = .*$", "instruction = 3", BASE, flags=re.M),
        "instruction",
        r"must be a non-empty string, got 3",
    )


def test_unknown_type_with_did_you_mean(tmp_path):
    fails(
        tmp_path,
        BASE.replace('floor = "surface"', 'floor = "surfac"'),
        "objects.floor",
        r"unknown type 'surfac'; did you mean 'surface'\?",
    )
    fails(
        tmp_path,
        BASE.replace('floor = "surface"', 'floor = "ground"'),
        "objects.floor",
        r"unknown type 'ground'; accepted: .*furniture.*surface",
    )
    fails(
        tmp_path,
        BASE.replace('floor = "surface"', "floor = 3"),
        "objects.floor",
        r"type must be a string, got 3",
    )


def test_objects_must_be_a_table(tmp_path):
    text = BASE.replace("[objects]", "objects = 3\n[unused]")
    fails(tmp_path, text, None)  # the unknown [unused] table or the bad objects: either way
    text = re.sub(r"\[objects\].*?\n\n", "[objects]\n\n", BASE, flags=re.S)
    fails(tmp_path, text, "objects", r'must be a table of name = "type" entries')


@pytest.mark.parametrize(
    ("old", "new", "field", "pattern"),
    [
        (
            '"(on paper_box wooden_table)",',
            '"(on paper_box)",',
            "state.init[0]",
            r"predicate on takes 2 argument\(s\)",
        ),
        (
            '"(on paper_box wooden_table)",',
            '"(onn paper_box wooden_table)",',
            "state.init[0]",
            r"unknown predicate 'onn'; did you mean 'on'\?",
        ),
        (
            '"(on paper_box wooden_table)",',
            '"(on paper_box wooden_tabel)",',
            "state.init[0]",
            r"unknown object 'wooden_tabel'; did you mean 'wooden_table'",
        ),
        (
            '"(on paper_box wooden_table)",',
            '"(opened paper_box)",',
            "state.init[0]",
            r"paper_box is of type portable but predicate opened needs type openable",
        ),
        (
            '"(on paper_box wooden_table)",',
            '"(not (on paper_box wooden_table))",',
            "state.init[0]",
            r"must be one positive atom, got '\(not \(on paper_box wooden_table\)\)'",
        ),
        (
            '"(on paper_box wooden_table)",',
            '"(on paper_box wooden_table) (find book)",',
            "state.init[0]",
            r"must be one positive atom",
        ),
        (
            '"(on paper_box wooden_table)",',
            '"(on paper_box wooden_table",',
            "state.init[0]",
            r"unclosed '\('",
        ),
        ('"(on paper_box wooden_table)",', "3,", "state.init[0]", r"must be a string, got 3"),
        (
            '"(find wooden_table)", "(find black_table)"',
            '"(find wooden_table)", "(at ?x)"',
            "state.init[6]",
            r"variable \?x is not declared",
        ),
    ],
)
def test_bad_init_atom(tmp_path, old, new, field, pattern):
    assert old in BASE
    fails(tmp_path, BASE.replace(old, new, 1), field, pattern)


def test_init_must_be_a_list(tmp_path):
    text = re.sub(r"init = \[.*?\n\]", 'init = "(on paper_box wooden_table)"', BASE, flags=re.S)
    fails(tmp_path, text, "state.init", r'must be a list of atoms like "\(on a b\)"')


@pytest.mark.parametrize(
    ("old", "new", "field", "pattern"),
    [
        ("summary =", "sumary =", "sumary", r"is not a task field; did you mean 'summary'\?"),
        ("instruction =", "instructions =", "instructions", r"did you mean 'instruction'\?"),
        (
            "[judge]",
            "[judge]\nweight = 3",
            "judge.weight",
            r"is not a task field; accepted: goal, reference_plan",
        ),
        ("[state]", "[state]\ngoal = 3", "state.goal", r"is not a task field; accepted: init"),
        ("[judge]", "[room]\nx = 1\n[judge]", "room", r"is not a task field"),
    ],
)
def test_unknown_field(tmp_path, old, new, field, pattern):
    assert old in BASE
    fails(tmp_path, BASE.replace(old, new, 1), field, pattern)


@pytest.mark.parametrize(
    ("goal", "pattern"),
    [
        ("(on paper_box blak_table)", r"unknown object 'blak_table'; did you mean 'black_table'\?"),
        ("(onn paper_box black_table)", r"unknown predicate 'onn'; did you mean 'on'\?"),
        ("(on paper_box)", r"predicate on takes 2 argument\(s\)"),
        ("(and (on paper_box black_table)", r"unclosed '\('"),
        ("on paper_box black_table", r"expected a formula in parentheses"),
    ],
)
def test_bad_goal(tmp_path, goal, pattern):
    text = BASE.replace('goal = "(on paper_box black_table)"', f'goal = "{goal}"')
    assert text != BASE
    fails(tmp_path, text, "judge.goal", pattern)


def test_missing_judge_or_goal(tmp_path):
    fails(tmp_path, BASE.split("[judge]")[0], "judge", r"is missing \(a table with 'goal'")
    text = re.sub(r"^goal = .*\n", "", BASE, flags=re.M)
    fails(tmp_path, text, None, r"'judge.goal': is missing")
    text = BASE.replace('goal = "(on paper_box black_table)"', 'goal = ""')
    fails(tmp_path, text, None, r"'judge.goal': must be a non-empty string, got ''")


@pytest.mark.parametrize("value", [None, '""'])
def test_a_missing_or_empty_goal_names_the_field_judge_goal(tmp_path, value):
    if value is None:
        text = re.sub(r"^goal = .*\n", "", BASE, flags=re.M)
    else:
        text = BASE.replace('goal = "(on paper_box black_table)"', f"goal = {value}")
    fails(tmp_path, text, "judge.goal")


@pytest.mark.parametrize(
    ("plan", "field", "pattern"),
    [
        ('["(fly paper_box)"]', "judge.reference_plan[0]", r"unknown action 'fly'"),
        (
            '["(move paper_box)", "(grasp drawer)"]',
            "judge.reference_plan[1]",
            r"drawer is a sliding, but \?obj must be a item",
        ),
        ('["(move paper_bx)"]', "judge.reference_plan[0]", r"did you mean 'paper_box'\?"),
        ('["(move)"]', "judge.reference_plan[0]", r"move takes 1 argument"),
        ("[3]", "judge.reference_plan[0]", r"must be a string, got 3"),
        ('"(stop)"', "judge.reference_plan", r"must be a list of actions"),
    ],
)
def test_bad_reference_plan(tmp_path, plan, field, pattern):
    text = re.sub(r"^reference_plan = .*$", f"reference_plan = {plan}", BASE, flags=re.M)
    assert text != BASE
    fails(tmp_path, text, field, pattern)


def test_bad_name(tmp_path):
    text = BASE.replace('name = "place_box"', 'name = "place box!"')
    fails(tmp_path, text, "name", r"must be letters, digits, '_' or '-', starting with a letter")
    text = BASE.replace('name = "place_box"', 'name = "1box"')
    fails(tmp_path, text, "name")


def test_not_toml(tmp_path):
    fails(tmp_path, "name = \n", None, r"not valid TOML: .*line 1")
    fails(tmp_path, BASE.replace("[judge]", "[judge"), None, r"not valid TOML")
    path = tmp_path / "binary.toml"
    path.write_bytes(b"\xff\xfe name = 'x'")
    with pytest.raises(TaskError, match=rf"{re.escape(str(path))}: not valid TOML"):
        load_task(path)


def test_a_missing_task_file(tmp_path):
    with pytest.raises(TaskError, match=r"cannot read task file .*nothere\.toml"):
        load_task(tmp_path / "nothere.toml")


def test_unknown_built_in_domain(tmp_path):
    fails(
        tmp_path,
        BASE.replace('domain = "room"', 'domain = "rooom"'),
        "domain",
        r"unknown built-in domain 'rooom'; did you mean 'room'\? \(or give a path",
    )


# --- users' own tasks and domains -------------------------------------------------------------

TINY_DOMAIN = textwrap.dedent(
    """\
    (define (domain tiny)
      (:requirements :strips :typing)
      (:types box table)
      (:predicates (on ?b - box ?t - table) (held ?b - box))
      (:action put
        :parameters (?b - box ?t - table)
        :precondition (held ?b)
        :effect (and (on ?b ?t) (not (held ?b)))))
    """
)
TINY_TASK = textwrap.dedent(
    """\
    name = "tiny"
    instruction = "Put the box on the table."
    domain = "tiny.pddl"

    [objects]
    Box1 = "box"
    t1 = "table"

    [state]
    init = ["(held box1)"]

    [judge]
    goal = "(on box1 t1)"
    reference_plan = ["put(box1, t1)"]
    """
)


def test_a_task_with_its_own_domain_file_relative_to_the_task(tmp_path):
    (tmp_path / "tiny.pddl").write_text(TINY_DOMAIN, encoding="utf-8")
    path = write(tmp_path, TINY_TASK, "tiny.toml")
    t = load_task(path)
    assert t.domain.name == "tiny" and t.domain.source == str(tmp_path / "tiny.pddl")
    assert set(t.objects) == {TypedObject("box1", "box"), TypedObject("t1", "table")}
    assert set(t.init.atoms) == {Atom("held", ("box1",))}
    assert t.reference_plan == (GroundAction("put", ("box1", "t1")),)
    assert t.title == "Tiny"  # a default title from the name
    assert t.summary == ""
    # any path works, absolute as well
    other = write(
        tmp_path, TINY_TASK.replace('"tiny.pddl"', f'"{tmp_path / "tiny.pddl"}"'), "abs.toml"
    )
    assert load_task(other).domain == t.domain


def test_an_error_in_a_users_domain_file_names_that_file(tmp_path):
    (tmp_path / "tiny.pddl").write_text(TINY_DOMAIN.replace("(held ?b)\n", "(hold ?b)\n"))
    path = write(tmp_path, TINY_TASK, "tiny.toml")
    with pytest.raises(
        IalpError,
        match=rf"{re.escape(str(tmp_path / 'tiny.pddl'))}:7: .*"
        r"unknown predicate 'hold'; did you mean 'held'\?",
    ):
        load_task(path)


def test_a_missing_domain_file_is_a_task_error_naming_the_field(tmp_path):
    path = write(tmp_path, TINY_TASK, "tiny.toml")  # tiny.pddl is not there
    try:
        load_task(path)
    except TaskError as e:
        assert f"{path}: field 'domain'" in str(e)
    except IalpError as e:
        raise AssertionError(f"{type(e).__name__}: {e}") from None
    else:
        raise AssertionError("loaded a task whose domain file does not exist")


def test_register_task_dir(tmp_path):
    (tmp_path / "tiny.pddl").write_text(TINY_DOMAIN, encoding="utf-8")
    write(tmp_path, TINY_TASK, "my_tiny.toml")
    write(tmp_path, "not a task", "notes.txt")
    try:
        assert register_task_dir(str(tmp_path)) == ["my_tiny"]
        assert get_task("my_tiny").name == "tiny"
        assert "my_tiny" in task_names()
    finally:
        TASKS.unregister("my_tiny")
    assert "my_tiny" not in task_names()


# --- object names -----------------------------------------------------------------------------


@pytest.mark.parametrize(
    "extra", ['"the floor" = "surface"', '"a(b" = "surface"', 'FLOOR = "surface"']
)
def test_object_names_must_be_pddl_names_and_unique(tmp_path, extra):
    text = BASE.replace('floor = "surface"', f'floor = "surface"\n{extra}')
    path = write(tmp_path, text)
    try:
        t = load_task(path)
    except TaskError as e:
        assert "field 'objects." in str(e)
        return
    problem = write_problem(t.domain, t.objects, t.init, t.goal)
    raise AssertionError(f"accepted objects {[o.name for o in t.objects]}; wrote:\n{problem}")


def test_a_bad_init_atom_is_not_called_a_goal(tmp_path):
    msg = fails(
        tmp_path, BASE.replace("(on paper_box wooden_table)", "(on paper_box)", 1), "state.init[0]"
    )
    assert "goal" not in msg, msg
