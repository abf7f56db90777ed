"""Goal generation: prompt, validation, re-asking with the parser's error, the grammar."""

from __future__ import annotations

import re

import pytest
from augment_fixtures import smollm2  # noqa: F401  (fixture)

from ialp.augment.goal import (
    GOAL_EXAMPLE,
    GoalAttempt,
    generate_goal,
    goal_grammar,
    goal_prompt,
)
from ialp.errors import ConfigError, UnknownNameError
from ialp.llm import make_backend
from ialp.pddl import And, Atom, Or, room_domain
from ialp.pddl.logic import atoms_of
from ialp.tasks import get_task

TASKS = ("place_box", "take_jacket", "take_pillbox", "insert_book", "lift_bucket")
DOMAIN = room_domain()
TASK = get_task("take_pillbox")
OBJECTS = TASK.objects


def test_valid_goal_on_the_first_attempt():
    llm = make_backend("scripted", replies=["(and (holding pill_box) (at user))"])
    gen = generate_goal(llm, TASK.instruction, DOMAIN, OBJECTS)
    assert gen.ok and gen.error() is None
    assert gen.goal == And((Atom("holding", ("pill_box",)), Atom("at", ("user",))))
    assert gen.attempts == (GoalAttempt("(and (holding pill_box) (at user))", None),)
    assert len(gen.completions) == 1 and gen.completion_groups() == ((gen.completions[0],),)
    [call] = llm.calls
    assert call.kwargs["grammar"] == goal_grammar(DOMAIN, OBJECTS)
    assert gen.to_dict()["goal"] == "(and (holding pill_box) (at user))"


def test_prompt_shape():
    chat = goal_prompt(TASK.instruction, DOMAIN, OBJECTS)
    assert [m.role for m in chat] == ["user", "assistant", "user"]
    rules, example, task = (m.content for m in chat)
    assert "Tiago" in rules and "(and ...)" in rules and "(or ...)" in rules
    assert "(on ?obj - locatable ?base - locatable)" in rules
    assert "(opened ?obj - openable)" in rules
    assert GOAL_EXAMPLE[0] in rules and example == GOAL_EXAMPLE[1]
    assert task.endswith(f"Instruction: {TASK.instruction}")
    assert "pill_box (portable)" in task and "user (person)" in task


def test_invalid_goal_is_reasked_with_the_parser_error():
    llm = make_backend(
        "scripted", replies=["(holding pill_box me)", "(and (holding pill_box) (at user))"]
    )
    gen = generate_goal(llm, TASK.instruction, DOMAIN, OBJECTS, constrained=False)
    assert gen.ok
    assert [a.error is None for a in gen.attempts] == [False, True]
    assert "holding takes 1 argument(s)" in gen.attempts[0].error
    second = llm.calls[1].prompt
    assert [m.role for m in second] == ["user", "assistant", "user", "assistant", "user"]
    assert second[3].content == "(holding pill_box me)"
    assert "holding takes 1 argument(s)" in second[4].content
    assert llm.calls[0].kwargs["seed"] == 0 and llm.calls[1].kwargs["seed"] == 1
    assert llm.calls[0].kwargs["grammar"] is None


def test_goal_is_none_after_max_attempts():
    llm = make_backend("scripted", replies=["pick up the pill box", "(bring pill_box user)", "x"])
    gen = generate_goal(llm, TASK.instruction, DOMAIN, OBJECTS, max_attempts=2)
    assert gen.goal is None and not gen.ok
    assert len(gen.attempts) == 2 and len(gen.completions) == 2
    assert "unknown predicate 'bring'" in gen.error()
    assert llm.replies_left == 1


@pytest.mark.parametrize(
    ("text", "error"),
    [
        ("(and)", "is empty"),
        ("(on pill_box kitchen)", "unknown object 'kitchen'"),
        ("(opened black_table)", "needs type openable"),
        ("", "empty"),
    ],
)
def test_rejected_goals_are_recorded(text, error):
    llm = make_backend("scripted", replies=[text or " "])
    gen = generate_goal(llm, TASK.instruction, DOMAIN, OBJECTS, max_attempts=1)
    assert gen.goal is None
    assert error in gen.attempts[0].error


def test_cut_off_goal_says_so():
    llm = make_backend("scripted", replies=["(and (holding pill_box) (at user))"])
    gen = generate_goal(llm, TASK.instruction, DOMAIN, OBJECTS, max_attempts=1, max_tokens=4)
    assert gen.goal is None
    assert gen.attempts[0].error.startswith("cut off at the token limit")


def test_predicates_can_be_restricted():
    llm = make_backend("scripted", replies=["(detected pill_box)", "(holding pill_box)"])
    gen = generate_goal(llm, TASK.instruction, DOMAIN, OBJECTS, predicates=["holding", "at", "on"])
    assert gen.goal == Atom("holding", ("pill_box",))
    assert "may not be used" in gen.attempts[0].error
    assert "(detected" not in llm.calls[0].prompt[0].content
    assert '"(detected"' not in llm.calls[0].kwargs["grammar"]
    with pytest.raises(UnknownNameError, match="predicate"):
        generate_goal(llm, TASK.instruction, DOMAIN, OBJECTS, predicates=["hold"])


def test_bad_arguments():
    llm = make_backend("scripted", replies=["(holding pill_box)"])
    with pytest.raises(ConfigError, match="max_attempts"):
        generate_goal(llm, TASK.instruction, DOMAIN, OBJECTS, max_attempts=0)
    with pytest.raises(ConfigError, match="objects"):
        generate_goal(llm, TASK.instruction, DOMAIN, ())


def _rules(grammar: str) -> dict[str, str]:
    return dict(line.split(" ::= ", 1) for line in grammar.strip().splitlines())


def test_grammar_atoms_are_arity_and_type_correct():
    rules = _rules(goal_grammar(DOMAIN, OBJECTS))
    atoms = rules["atom"].split(" | ")
    assert len(atoms) == len(DOMAIN.predicates)
    by_pred = {a.split('"')[1][1:]: a for a in atoms}
    for name, params in DOMAIN.predicates.items():
        assert by_pred[name].count('" "') == len(params)
    opened_type = re.search(r"(t\d+-openable)", by_pred["opened"]).group(1)
    assert set(re.findall(r'"(\w+)"', rules[opened_type])) == {"drawer", "door"}
    loc = re.search(r"(t\d+-locatable)", by_pred["on"]).group(1)
    assert set(re.findall(r'"(\w+)"', rules[loc])) == {o.name for o in OBJECTS}
    assert "(and" in rules["f2"] and "(or" in rules["f1"] and "(not " in rules["lit"]


def test_grammar_leaves_out_predicates_without_objects():
    box = [o for o in OBJECTS if o.name == "paper_box"]
    rules = _rules(goal_grammar(DOMAIN, box))
    assert "(opened" not in rules["atom"]  # no openable object
    assert "(on" in rules["atom"]


# -- integration: the real SmolLM2 ------------------------------------------------------------


@pytest.mark.integration
@pytest.mark.parametrize("task_name", TASKS)
def test_constrained_goal_is_always_valid(smollm2, task_name):  # noqa: F811
    task = get_task(task_name)
    gen = generate_goal(smollm2, task.instruction, task.domain, task.objects, max_attempts=1)
    assert gen.ok, gen.attempts
    assert gen.completions[0].complete
    assert isinstance(gen.goal, Atom | And | Or)
    names = {o.name for o in task.objects}
    assert all(set(a.args) <= names for a in atoms_of(gen.goal))
