"""The goal space and the choice of a goal (ialp.augment.goal_choice)."""

from __future__ import annotations

from ialp.augment.goal_choice import GoalSpace
from ialp.pddl.logic import And
from ialp.pddl.model import State
from ialp.pddl.text import parse_goal
from ialp.tasks import get_task

SCENE = get_task("take_pillbox")


def _atom(text: str):
    return parse_goal(text, SCENE.domain, SCENE.objects)


def test_a_now_variable_binds_every_thing_it_holds_for():
    # "clear the wooden table" with two things on it: both come off, not only the first
    state = State.of(set(SCENE.init.atoms) | {_atom("(on book wooden_table)")})
    space = GoalSpace(SCENE.domain, SCENE.objects, state)
    f, why = space.parse("(not (on ?now wooden_table))")
    assert why == "" and isinstance(f, And)
    assert set(f.args) == {
        _atom("(not (on book wooden_table))"),
        _atom("(not (on paper_box wooden_table))"),
    }


def test_a_now_variable_that_nothing_satisfies_says_so():
    space = GoalSpace(SCENE.domain, SCENE.objects, SCENE.init)
    f, why = space.parse("(not (on ?now white_table))")
    assert f is None and "nothing the robot believes" in why


def test_a_now_literal_is_kept_as_the_robot_believes_it():
    # "leave the door alone": shut in the scene, so kept shut; open, so kept open
    space = GoalSpace(SCENE.domain, SCENE.objects, SCENE.init)
    assert space.parse("(now (opened door))") == (_atom("(not (opened door))"), "")
    opened = State.of(set(SCENE.init.atoms) | {_atom("(opened door)")})
    kept = GoalSpace(SCENE.domain, SCENE.objects, opened)
    assert kept.parse("(now (opened door))") == (_atom("(opened door)"), "")
    f, why = space.parse("(now (opened book))")  # not a thing that opens: why not
    assert f is None and why


def test_an_any_variable_is_any_object_of_its_type():
    # "shelve the book" in the room: "(on ?x ?any_shelf)", the one shelf
    space = GoalSpace(SCENE.domain, SCENE.objects, SCENE.init)
    f, why = space.parse("(on book ?any_shelf)")
    assert why == "" and f == _atom("(on book bookshelf)")
    tables, _ = space.parse("(on book ?any_surface)")  # four surfaces: any of them
    assert tables == _atom(
        "(or (on book wooden_table) (on book black_table) (on book white_table) (on book floor))"
    )
    none, why = space.parse("(on book ?any_fridge)")
    assert none is None and "names no type" in why
    only = GoalSpace(SCENE.domain, [o for o in SCENE.objects if o.type != "shelf"], SCENE.init)
    none, why = only.parse("(on book ?any_shelf)")
    assert none is None and "shelf" in why


def test_a_denial_of_what_can_never_hold_is_vacuous():
    space = GoalSpace(SCENE.domain, SCENE.objects, SCENE.init)
    assert space.vacuous(_atom("(not (in user drawer))"))  # no action puts the user in it
    assert not space.vacuous(_atom("(not (in pill_box drawer))"))  # it is in it now
    assert not space.vacuous(_atom("(not (on book white_table))"))  # it could be put there
