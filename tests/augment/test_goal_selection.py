"""Goal selection by scoring: English readings of goals, PMI ranking, the trace record."""

from __future__ import annotations

import pytest
from augment_fixtures import minilm, smollm2  # noqa: F401  (fixtures)

from ialp.augment.goal import (
    PREDICATE_GLOSSES,
    gloss_goal,
    gloss_prompt,
    goal_candidates,
    select_goal,
)
from ialp.errors import ConfigError, UnknownNameError
from ialp.llm.types import Scored, TokenLogprob
from ialp.pddl import Atom, room_domain
from ialp.pddl.logic import And, Not, Or
from ialp.pddl.text import parse_goal
from ialp.tasks import get_task

DOMAIN = room_domain()
TASK = get_task("take_pillbox")
OBJS = tuple(o for o in TASK.objects if o.name in ("pill_box", "drawer", "user"))


def _sensed():
    """What the robot senses at the start (the symbolic world's percepts), never its truth."""
    from ialp.pddl.model import State
    from ialp.world import SymbolicWorld

    obs = SymbolicWorld().reset(TASK)
    return State.of(Atom(p.predicate, p.args) for p in obs.percepts if p.value)


SENSED = _sensed()


def test_gloss_reads_atoms_conjunctions_and_the_speaker():
    carry = And((Atom("holding", ("pill_box",)), Atom("at", ("user",))))
    assert gloss_goal(carry) == "the robot holds the pill box and the robot is with you"
    assert gloss_goal(Atom("on", ("book", "bookshelf"))) == "the book is on the bookshelf"
    assert gloss_goal(Or((Atom("opened", ("door",)), Atom("at", ("door",))))) == (
        "the door is open or the robot is at the door"
    )
    assert gloss_goal(Not(Atom("opened", ("drawer",)))) == "it is not so that the drawer is open"
    assert gloss_goal(Atom("at", ("user",)), speaker=None) == "the robot is at the user"
    # a predicate without a reading still reads as something
    assert gloss_goal(Atom("wiped", ("black_table",)), {}) == "wiped holds for the black table"
    assert set(DOMAIN.predicates) <= set(PREDICATE_GLOSSES)


def test_gloss_with_too_few_arguments_is_a_clear_error():
    with pytest.raises(ConfigError, match="more arguments"):
        gloss_goal(Atom("on", ("book",)), {"on": "{0} is on {1}"})


def test_gloss_prompt_has_the_worked_example_and_a_calibration_twin():
    with_i, without = gloss_prompt("Open the drawer."), gloss_prompt(None)
    assert with_i[:2] == without[:2]
    assert with_i[1].content == "Afterwards, the green mug is on the kitchen counter."
    assert with_i[2].content == "Instruction: Open the drawer."
    assert without[2].content == "Instruction: (none)"


class _TableBackend:
    """Scores each continuation from a table keyed by (instruction given?, sentence)."""

    name, model = "table", "t"

    def __init__(self, with_instruction: dict[str, float], without: dict[str, float]):
        self.tables = {True: with_instruction, False: without}
        self.calls: list[bool] = []

    def score(self, prefix, continuations, *, include_end=False):
        given = prefix[-1].content != "Instruction: (none)"
        self.calls.append(given)
        out = []
        for c in continuations:
            lp = self.tables[given].get(c, -30.0)
            out.append(Scored(c, lp, (TokenLogprob(c, lp),)))
        return out


def _sentence(goal: str) -> str:
    return f"Afterwards, {gloss_goal(parse_goal(goal, DOMAIN, TASK.objects))}."


def test_pmi_prefers_what_the_instruction_adds_over_what_is_likely_anyway():
    short, carry = "(holding pill_box)", "(and (holding pill_box) (at user))"
    be = _TableBackend(
        {_sentence(short): -5.0, _sentence(carry): -8.0},  # the short one is likelier...
        {_sentence(short): -6.0, _sentence(carry): -14.0},  # ...but the instruction adds less
    )
    sel = select_goal(be, "Take the pill box to me.", DOMAIN, OBJS, exclude=SENSED)
    assert str(sel.goal) == carry and be.calls == [True, False]
    rec = sel.to_dict()
    assert rec["method"] == "score-pmi" and rec["candidates"][0]["text"] == carry
    assert rec["candidates"][0]["rank_by"] == pytest.approx(6.0)
    assert rec["candidates"][0]["english"].startswith("the robot holds the pill box")
    # the plain method takes the best mean log-probability after the PDDL prompt instead
    plain = select_goal(be, "Take the pill box to me.", DOMAIN, OBJS, method="score")
    assert plain.to_dict()["method"] == "score" and be.calls[-1] is True


def test_candidates_already_true_are_left_out_and_unknown_methods_refused():
    texts = goal_candidates(DOMAIN, OBJS)
    assert "(reachable drawer)" in texts  # holds initially: excluded below
    be = _TableBackend({}, {})
    sel = select_goal(be, "Take the pill box to me.", DOMAIN, OBJS, exclude=SENSED)
    assert "(reachable drawer)" not in [c[0] for c in sel.candidates]
    with pytest.raises(UnknownNameError, match="score-pmi"):
        select_goal(be, "x", DOMAIN, OBJS, method="pmi")


@pytest.mark.integration
@pytest.mark.parametrize(
    ("name", "method"),
    [
        ("place_box", "score-pmi"),
        ("lift_bucket", "score-pmi"),
        *((t, "read") for t in ("place_box", "lift_bucket", "take_jacket", "take_pillbox",
                                "insert_book")),
    ],
)  # fmt: skip
def test_real_model_finds_the_goal_from_what_the_robot_knows(smollm2, minilm, name, method):  # noqa: F811
    """A goal method, given only what the augmentation itself knows at the first step — the
    objects it extracted from the instruction and matched, and what was *sensed* (never the
    world's true state, nor the gold goal's objects) — finds the task's goal: ``score-pmi``
    for the two tasks it finds, the default ``read`` for all five (``ialp bench goals``
    measures more)."""
    from ialp.augment.augmenter import AugmentConfig, Augmenter
    from ialp.pddl.logic import equivalent
    from ialp.world import SymbolicWorld

    task = get_task(name)
    obs = SymbolicWorld().reset(task)
    aug = Augmenter(smollm2, task.domain, AugmentConfig(goal=method), matcher=minilm)
    aug.reset(task.instruction, obs)
    built = aug.build(obs)
    assert built.context is not None, built.goal_error
    sel = built.record["goal_selection" if method == "score-pmi" else "goal_reading"]
    assert equivalent(built.context.goal, task.goal), sel


def test_augment_config_takes_glosses_for_a_domain_of_ones_own():
    from ialp.augment.augmenter import AugmentConfig

    cfg = AugmentConfig(glosses={"wiped": "{0} is clean"})
    assert cfg.glosses == (("wiped", "{0} is clean"),)
    assert gloss_goal(
        Atom("wiped", ("black_table",)), {**PREDICATE_GLOSSES, **dict(cfg.glosses)}
    ) == ("the black table is clean")
    with pytest.raises(ConfigError, match="pair of strings"):
        AugmentConfig(glosses=(("wiped",),))
