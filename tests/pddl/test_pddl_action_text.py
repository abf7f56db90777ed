"""``parse_action``: the forms LLMs write, and only ActionError for everything else."""

from __future__ import annotations

import random

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from ialp.errors import ActionError, IalpError, ParseError
from ialp.pddl import GroundAction, parse_action, room_domain, semantics_for
from ialp.tasks import get_task

ROOM = room_domain()
OBJECTS = get_task("place_box").objects
GROUND = semantics_for(ROOM, tuple(sorted(OBJECTS))).ground_actions
GROUND_SET = frozenset(GROUND)
NAMES = sorted(ROOM.actions)
OBJECT_NAMES = sorted(o.name for o in OBJECTS)


def parse(text: str) -> GroundAction:
    return parse_action(text, ROOM, OBJECTS)


# --- valid forms ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "text",
    [
        "(grasp paper_box)",
        "grasp(paper_box)",
        "grasp paper_box",
        "GRASP PAPER_BOX",
        "(Grasp Paper_Box)",
        "  (  grasp   paper_box  )  ",
        "(grasp\tpaper_box)",
        "(grasp\n paper_box\n)",
        "grasp ( paper_box )",
        "grasp(paper_box).",
        "(grasp paper_box).",
        "grasp paper_box.",
        "`(grasp paper_box)`",
        "``grasp(paper_box)``",
        "```\n(grasp paper_box)\n```",
        "```pddl\n(grasp paper_box)\n```",
        "```lisp (grasp paper_box) ```",
        "'(grasp paper_box)'",
        '"grasp paper_box"',
        "\u00a0grasp\u00a0paper_box\u00a0",
    ],
)
def test_one_argument_forms(text):
    assert parse(text) == GroundAction("grasp", ("paper_box",))


@pytest.mark.parametrize(
    "text",
    [
        "place(paper_box, black_table)",
        "place(paper_box,black_table)",
        "place( paper_box ,  black_table )",
        "place(paper_box black_table)",
        "(place paper_box black_table)",
        "(place paper_box, black_table)",
        "place paper_box black_table",
        "place paper_box, black_table",
        "PLACE(Paper_Box, Black_Table).",
        "```\nplace(paper_box, black_table)\n```",
    ],
)
def test_two_argument_forms(text):
    assert parse(text) == GroundAction("place", ("paper_box", "black_table"))


@pytest.mark.parametrize(
    "text", ["(stop)", "stop", "stop()", "STOP.", "`stop`", "(alert)", "alert()"]
)
def test_no_argument_forms(text):
    assert parse(text).args == ()
    assert parse(text).name in ("stop", "alert")


def test_without_objects_only_name_and_arity_are_checked():
    assert parse_action("grasp(anything)", ROOM) == GroundAction("grasp", ("anything",))
    with pytest.raises(ActionError, match=r"'thing!' is not an object name"):
        parse_action("grasp thing!", ROOM)
    with pytest.raises(ActionError, match=r"grasp takes 1 argument"):
        parse_action("grasp a b", ROOM)


# --- hostile inputs ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("(graps paper_box)", r"unknown action 'graps'; did you mean 'grasp'\?"),
        ("pick paper_box", r"unknown action 'pick'; accepted: adjust, alert, grasp"),
        ("(grasp paper_bx)", r"unknown object 'paper_bx'; did you mean 'paper_box'\?"),
        ("(grasp paper-box)", r"unknown object 'paper-box'; did you mean 'paper_box'\?"),
        ("(grasp)", r"grasp takes 1 argument\(s\) \(grasp \?obj - item\), got 0"),
        ("(grasp paper_box book)", r"grasp takes 1 argument\(s\).*got 2: paper_box book"),
        (
            "place(paper_box)",
            r"place takes 2 argument\(s\) \(place \?obj - portable \?pla - surface\)",
        ),
        ("(stop now)", r"stop takes 0 argument\(s\)"),
        ("(grasp drawer)", r"grasp: drawer is a sliding, but \?obj must be a item \(e\.g\. "),
        ("(move)", r"move takes 1 argument"),
        ("", r"empty action text"),
        ("   ", r"empty action text"),
        ("```\n```", r"empty action text"),
        ("...", r"empty action text"),
        ("(grasp paper_box", r"unbalanced parentheses"),
        ("(grasp (paper_box))", r"nested parentheses"),
        ("grasp(paper_box))", r"nested parentheses"),
        ("grasp(paper_box,)", r"empty argument"),
        ("grasp paper_box)", r"cannot read .* as an action; accepted forms"),
        ("I will grasp the paper box.", r"unknown action 'i'|not an action name"),
        ("1. (grasp paper_box)", r"not an action name"),
        ("x" * 401, r"at most 400"),
    ],
)
def test_hostile_inputs_raise_action_error_with_a_clear_message(text, message):
    with pytest.raises(ActionError, match=message) as e:
        parse(text)
    assert isinstance(e.value, ParseError) and isinstance(e.value, IalpError)


@pytest.mark.parametrize("value", [None, 3, b"(stop)", ["stop"]])
def test_non_strings_raise_action_error(value):
    with pytest.raises(ActionError, match="must be a string"):
        parse(value)  # type: ignore[arg-type]


@pytest.mark.parametrize("text", ["()", "( )", ",", " , ", "(,)", "`()`"])
def test_empty_parentheses_and_bare_commas_raise_action_error(text):
    with pytest.raises(ActionError):
        parse(text)


# --- properties -------------------------------------------------------------------------------

SPACES = [" ", "  ", "\t", "\n", " \n  ", "\u00a0"]
OPT_SPACES = ["", "", "", " ", "  ", "\t", "\n", " \n "]
WRAPS = ["", "", "", "`", "``", "'", '"', "```\n", "```pddl\n"]
SEEDS = st.integers(min_value=0, max_value=2**64)
# Strategies draw one ground action and one seed; the rendering itself is plain Python
# (random.Random(seed)), which keeps 3000 examples fast. derandomize=True makes it all fixed.


def random_case(rng: random.Random, word: str) -> str:
    return "".join(c.upper() if rng.random() < 0.5 else c for c in word)


def render(action: GroundAction, rng: random.Random) -> str:
    """One way an LLM might write ``action``: any form, case, spacing, period and wrapper."""
    name = random_case(rng, action.name)
    args = [random_case(rng, a) for a in action.args]
    opt = lambda: rng.choice(OPT_SPACES)  # noqa: E731
    form = rng.choice(["paren", "call", "bare"])
    if form == "paren":
        seps = [rng.choice(SPACES) if rng.random() < 0.7 else opt() + "," + opt() for _ in args]
        body = name + "".join(sep + a for sep, a in zip(seps, args, strict=True))
        text = f"({opt()}{body}{opt()})"
    elif form == "call":
        inner = ",".join(opt() + a + opt() for a in args) if args else opt()
        text = f"{name}{opt()}({inner})"
    else:
        seps = [rng.choice([" ", "  ", "\t", ", ", " , ", "\u00a0"]) for _ in args]
        text = name + "".join(sep + a for sep, a in zip(seps, args, strict=True))
    if rng.random() < 0.3:
        text += "."
    wrap = rng.choice(WRAPS)
    if wrap.startswith("```"):
        text = f"{wrap}{text}\n```"
    elif wrap:
        text = f"{wrap}{text}{wrap}"
    return opt() + text + opt()


@st.composite
def renderings(draw) -> tuple[GroundAction, str]:
    action = draw(st.sampled_from(GROUND))
    return action, render(action, random.Random(draw(SEEDS)))


@settings(max_examples=3000)
@given(renderings())
@example((GroundAction("place", ("paper_box", "black_table")), "place(paper_box, black_table)"))
def test_valid_structured_inputs_parse_to_the_right_ground_action(case):
    action, text = case
    assert parse(text) == action


PUNCTUATION = [*"()`,.;:'\" _-?!\n\t", "xx", "```", "(and", "))", "\u00a0", "\u200b"]


def mutate(rng: random.Random, text: str) -> str:
    """A near miss: a few typos, stray punctuation, extra or swapped real names."""
    for _ in range(rng.randint(1, 3)):
        op = rng.randrange(6)
        i = rng.randrange(max(len(text), 1))
        if op == 0 and text:
            text = text[:i] + text[i + 1 :]  # drop a character
        elif op == 1:
            text = text[:i] + rng.choice(PUNCTUATION) + text[i:]  # insert punctuation
        elif op == 2 and text:
            text = text[:i] + text[i] * 2 + text[i + 1 :]  # double a character
        elif op == 3 and len(text) > 1:
            j = min(i + 1, len(text) - 1)
            text = text[:i] + text[j] + text[i] + text[j + 1 :]  # swap neighbours
        elif op == 4:
            text = text + " " + rng.choice(OBJECT_NAMES + NAMES)  # an extra word
        else:
            words = text.split()
            if words:  # a word replaced by another real name (maybe of the wrong type)
                words[rng.randrange(len(words))] = rng.choice(OBJECT_NAMES + NAMES)
                text = " ".join(words)
    return text


@st.composite
def near_misses(draw) -> str:
    _, text = draw(renderings())
    return mutate(random.Random(draw(SEEDS)), text)


def only_action_errors(text: str) -> None:
    try:
        got = parse(text)
    except ActionError as e:
        assert str(e)  # a message, always
        return
    # whatever parses is a ground action of the domain over the scene (names and types valid)
    assert got in GROUND_SET, (text, got)


@settings(max_examples=3000)
@given(near_misses())
def test_near_misses_raise_only_action_error_or_parse_to_a_valid_action(text):
    only_action_errors(text)


@settings(max_examples=3000)
@given(st.text(max_size=60))
def test_arbitrary_text_raises_only_action_error(text):
    only_action_errors(text)


@settings(max_examples=1000)
@given(st.text(alphabet="()`'\",.;: \n\tgraspmoveplacebox_-", max_size=40))
def test_arbitrary_action_like_text_raises_only_action_error(text):
    only_action_errors(text)


@settings(max_examples=300)
@given(st.text(alphabet=" (),`.\n", min_size=1, max_size=12))
def test_punctuation_only_text_raises_only_action_error(text):
    only_action_errors(text)
