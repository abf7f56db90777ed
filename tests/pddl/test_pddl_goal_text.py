"""``parse_goal``: goals as LLMs write them, grounded over the scene; clear ParseErrors."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ialp.errors import ActionError, IalpError, ParseError
from ialp.pddl import FALSE, And, Atom, Not, Or, State, holds, parse_goal, room_domain
from ialp.tasks import get_task

ROOM = room_domain()
OBJECTS = get_task("place_box").objects
ON = Atom("on", ("paper_box", "black_table"))
HOLD = Atom("holding", ("blue_jacket",))
AT_DOOR = Atom("at", ("door",))


def goal(text: str, **kw) -> object:
    return parse_goal(text, ROOM, OBJECTS, **kw)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("(on paper_box black_table)", ON),
        ("(ON Paper_Box BLACK_TABLE)", ON),
        ("  (on   paper_box\n   black_table)  ", ON),
        ("(and (holding blue_jacket) (at door))", And((HOLD, AT_DOOR))),
        ("(holding blue_jacket)\n(at door)", And((HOLD, AT_DOOR))),
        ("(holding blue_jacket) (at door)", And((HOLD, AT_DOOR))),
        ("(and\n  (holding\n    blue_jacket)\n  (at door))", And((HOLD, AT_DOOR))),
        ("(or (on paper_box black_table) (holding blue_jacket))", Or((ON, HOLD))),
        ("(not (holding blue_jacket))", Not(HOLD)),
        ("(and (at door) (not (holding blue_jacket)))", And((AT_DOOR, Not(HOLD)))),
        ("(not (not (at door)))", AT_DOOR),
        ("(:goal (on paper_box black_table))", ON),
        ("(:GOAL (and (holding blue_jacket) (at door)))", And((HOLD, AT_DOOR))),
        ("Goal: (on paper_box black_table)", ON),
        ("goal:(on paper_box black_table)", ON),
        ("The goal is: (on paper_box black_table)", ON),
        ("Goal: (:goal (on paper_box black_table))", ON),
        ("```pddl\n(:goal (on paper_box black_table))\n```", ON),
        ("`(on paper_box black_table)`", ON),
        ("(and (on paper_box black_table) ; the box\n (at door))", And((ON, AT_DOOR))),
        ("(and (on paper_box black_table) (and (at door)))", And((ON, AT_DOOR))),
        ("(imply (holding blue_jacket) (at door))", Or((Not(HOLD), AT_DOOR))),
        ("(not (= door door))", FALSE),
        ("(and (at door) (not (= door user)))", AT_DOOR),
    ],
)
def test_goal_forms(text, expected):
    assert goal(text) == expected


@pytest.mark.parametrize("text", ["()", "(and)", "(= door door)", "(and (and) (= user user))"])
def test_a_goal_that_is_always_true_is_rejected(text):
    with pytest.raises(ParseError, match="always true"):
        goal(text)


def test_quantifiers_are_expanded_over_the_scene():
    g = goal("(exists (?x - portable) (on ?x black_table))")
    portable = sorted(o.name for o in OBJECTS if o.type == "portable")
    assert g == Or(tuple(Atom("on", (p, "black_table")) for p in portable))
    g = goal("(forall (?d - openable) (not (opened ?d)))")
    assert g == And((Not(Atom("opened", ("door",))), Not(Atom("opened", ("drawer",)))))
    g = goal("(forall (?x - heavy) (on ?x white_table))")
    assert g == Atom("on", ("blue_bucket", "white_table"))


def test_a_parsed_goal_is_ground_and_evaluates_on_states():
    g = goal("(and (holding blue_jacket) (or (at door) (at user)))")
    assert holds(g, State.of([HOLD, Atom("at", ("user",))]).atoms)
    assert not holds(g, State.of([HOLD]).atoms)


def test_every_task_goal_parses_to_what_its_file_says():
    for name in ("insert_book", "lift_bucket", "place_box", "take_jacket", "take_pillbox"):
        t = get_task(name)
        assert goal(f"Goal: (:goal {t.goal})") == t.goal


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("(onn paper_box black_table)", r"unknown predicate 'onn'; did you mean 'on'\?"),
        ("(holds paper_box)", r"unknown predicate 'holds'; did you mean 'holding'\?"),
        ("(on paper_box)", r"predicate on takes 2 argument\(s\) \(\?obj - locatable \?base"),
        ("(holding robot paper_box)", r"predicate holding takes 1 argument\(s\).*got 2"),
        ("(on paper_box blak_table)", r"unknown object 'blak_table'; did you mean 'black_table'\?"),
        ("(on paper_box table)", r"unknown object 'table'"),
        ("(opened paper_box)", r"paper_box is of type portable but predicate opened needs"),
        ("(on ?x black_table)", r"variable \?x is not declared"),
        ("(and (on paper_box black_table)", r"1 unclosed '\('"),
        ("(on paper_box black_table))", r"unbalanced '\)'"),
        ("on paper_box black_table", r"expected a formula in parentheses, found on"),
        ("(not (on paper_box black_table) (at door))", r"\(not \.\.\.\) takes exactly one"),
        ("(imply (at door))", r"\(imply A B\) takes exactly two"),
        ("(when (at door) (at user))", r"\(when \.\.\.\) is an effect, not a formula"),
        ("(on (paper_box) black_table)", r"argument of on must be a name"),
        ("((on paper_box black_table))", r"expected a predicate name"),
        ("(exists (?x - thing) (on ?x door))", r"unknown type 'thing'"),
        ("(= door)", r"\(= a b\) takes exactly two terms"),
        ("", r"empty goal"),
        ("Goal:", r"empty goal"),
        ("```\n```", r"empty goal"),
    ],
)
def test_invalid_goals_raise_parse_errors_naming_the_problem(text, message):
    with pytest.raises(ParseError, match=message) as e:
        goal(text, source="llm goal")
    assert not isinstance(e.value, ActionError)
    assert str(e.value).startswith("llm goal")  # the source is named


def test_goal_errors_carry_source_and_line():
    with pytest.raises(ParseError) as e:
        goal("(and\n (at door)\n (onn paper_box black_table))", source="step 3")
    assert e.value.source == "step 3"
    assert e.value.line == 3
    assert str(e.value).startswith("step 3:3: ")
    assert "did you mean 'on'" in e.value.reason


@settings(max_examples=1000)
@given(st.text(alphabet="()`:;, \n\tonheldiagpcmrx_-?=", max_size=50))
def test_arbitrary_goal_text_raises_only_parse_error(text):
    try:
        g = goal(text)
    except ParseError as e:
        assert isinstance(e, IalpError) and str(e)
        return
    holds(g, frozenset())  # whatever parses is ground and evaluable


def test_equivalence_is_by_meaning():
    from ialp.pddl.logic import And, Atom, Not, Or, equivalent

    p, q = Atom("opened", ("door",)), Atom("at", ("door",))
    assert equivalent(And((p, q)), And((q, p)))
    assert equivalent(Not(Not(p)), p)
    assert equivalent(Not(And((p, q))), Or((Not(p), Not(q))))  # De Morgan
    assert not equivalent(Not(p), p)
    assert not equivalent(Or((p, q)), And((p, q)))
    with pytest.raises(ValueError, match="ground"):
        equivalent(Atom("at", ("?x",)), p)
