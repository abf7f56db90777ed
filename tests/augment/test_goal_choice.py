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
