"""Promptable predicates: on/in from the LLM, holding/opened from a VLM or the sensors."""

from __future__ import annotations

import math

import numpy as np
import pytest
from augment_fixtures import smollm2  # noqa: F401  (fixture)

from ialp.augment.predicates import Predicate, PredicateContext
from ialp.augment.promptable import (
    RELATION_ANSWERS,
    RelationPredicate,
    SensedOrVisionPredicate,
    ask_relations,
    parse_truth,
    relation_prompt,
    sense_or_ask,
)
from ialp.errors import BackendError, ConfigError
from ialp.facts import Fact
from ialp.llm import make_backend
from ialp.llm.scripted import ScriptedBackend
from ialp.pddl import Atom
from ialp.tasks import get_task
from ialp.world.base import CameraFrame, Observation

TASK = get_task("place_box")
HISTORY = ["(move paper_box): succeeded", "(scan paper_box): succeeded"]
ON_BOX_TABLE = Atom("on", ("paper_box", "wooden_table"))
IN_BOX_TABLE = Atom("in", ("paper_box", "wooden_table"))
ON_BOX_BLACK = Atom("on", ("paper_box", "black_table"))


class NoChatScoring(ScriptedBackend):
    """Scripted double of an OpenAI-compatible endpoint: it cannot score a chat prefix."""

    def score(self, prefix, continuations, *, include_end=False):
        raise BackendError("cannot score a chat prefix")


def observation(*, frame: bool = False, holding: bool | None = True) -> Observation:
    percepts = []
    if holding is not None:
        percepts.append(
            Fact(Atom("holding", ("paper_box",)), holding, "world-sensor:gripper", {"force": 3.5})
        )
    percepts.append(Fact(Atom("opened", ("drawer",)), False, "world-sensor:joint-encoder"))
    frames = ()
    if frame:
        rgb = np.zeros((8, 8, 3), dtype=np.uint8)
        rgb[2:6, 2:6] = (200, 120, 40)
        frames = (CameraFrame("head", rgb=rgb),)
    return Observation(step=3, objects=TASK.objects, percepts=tuple(percepts), frames=frames)


# -- on / in -------------------------------------------------------------------------------------


def test_relations_are_scored_once_per_pair_and_normalised():
    llm = make_backend("scripted", logprobs={"on": -0.2, "in": -2.0, "none": -3.0})
    batch = ask_relations(
        llm, TASK.instruction, HISTORY, [ON_BOX_TABLE, IN_BOX_TABLE, ON_BOX_BLACK]
    )
    assert batch.calls == 2  # two pairs, three atoms
    assert [c.method for c in llm.calls] == ["score", "score"]
    assert all(c.kwargs["continuations"] == RELATION_ANSWERS for c in llm.calls)
    on, inside, other = batch.facts
    assert (on.atom, on.value, on.source) == (ON_BOX_TABLE, True, "llm")
    assert (inside.atom, inside.value) == (IN_BOX_TABLE, False)
    assert other.value is True and other.evidence["pair"] == ["paper_box", "black_table"]
    p = on.evidence["p"]
    assert math.isclose(sum(p.values()), 1.0)
    assert on.evidence["answer"] == "on" and on.evidence["method"] == "score"
    assert math.isclose(on.evidence["p_true"], p["on"]) and p["on"] > 0.7
    assert math.isclose(inside.evidence["p_true"], p["in"])
    assert len(batch.scored) == 6 and [len(g) for g in batch.completion_groups()] == [3, 3]


def test_none_wins_when_it_is_the_most_probable():
    llm = make_backend("scripted", logprobs={"on": -2.5, "in": -3.0, "none": -0.1})
    on, inside = ask_relations(llm, TASK.instruction, HISTORY, [ON_BOX_TABLE, IN_BOX_TABLE]).facts
    assert (on.value, inside.value) == (False, False)
    assert on.evidence["answer"] == "none"


def test_relation_prompt_puts_the_shared_context_first():
    a = relation_prompt(TASK.instruction, HISTORY, "paper_box", "wooden_table")[0].content
    b = relation_prompt(TASK.instruction, HISTORY, "paper_box", "black_table")[0].content
    shared = a[: a.index("What is")]
    assert b.startswith(shared)
    assert TASK.instruction in shared and "- (scan paper_box): succeeded" in shared
    assert "between paper box and wooden table" in a
    assert "Return on, in or none only." in a
    empty = relation_prompt(TASK.instruction, [], "paper_box", "wooden_table")[0].content
    assert "(none yet)" in empty
    long = relation_prompt(TASK.instruction, [f"(scan x{i}): ok" for i in range(30)], "a", "b")
    assert "(10 earlier actions not shown)" in long[0].content


def test_backend_without_chat_scoring_falls_back_to_a_parsed_answer():
    llm = NoChatScoring(replies=["In.", "maybe"])
    batch = ask_relations(llm, TASK.instruction, HISTORY, [IN_BOX_TABLE, ON_BOX_BLACK])
    assert batch.calls == 2 and len(batch.completions) == 2
    inside, other = batch.facts
    assert inside.value is True and inside.evidence["method"] == "generate"
    assert inside.evidence["raw"] == "In." and "fallback_reason" in inside.evidence
    assert 0 < inside.evidence["p_answer"] <= 1
    assert other.value is False and other.evidence["answer"] is None
    assert "cannot read 'maybe'" in other.evidence["error"]
    with pytest.raises(BackendError):
        ask_relations(NoChatScoring(), TASK.instruction, HISTORY, [IN_BOX_TABLE], method="score")


def test_ask_relations_rejects_other_atoms():
    llm = make_backend("scripted")
    with pytest.raises(ConfigError, match="on a b"):
        ask_relations(llm, TASK.instruction, HISTORY, [Atom("holding", ("paper_box",))])
    with pytest.raises(ConfigError, match="method"):
        ask_relations(llm, TASK.instruction, HISTORY, [ON_BOX_TABLE], method="vote")


def test_relation_predicate_follows_the_plugin_contract():
    plugin = RelationPredicate("in")
    assert isinstance(plugin, Predicate) and plugin.kind == "promptable"
    llm = make_backend("scripted", logprobs={"on": -3.0, "in": -0.1, "none": -2.0})
    ctx = PredicateContext(instruction=TASK.instruction, history=HISTORY, backend=llm)
    fact = plugin.evaluate(observation(), ("paper_box", "wooden_table"), ctx)
    assert (fact.atom, fact.value, fact.source) == (IN_BOX_TABLE, True, "llm")
    with pytest.raises(ConfigError, match="needs an LLM"):
        plugin.evaluate(observation(), ("paper_box", "wooden_table"), PredicateContext())
    with pytest.raises(ConfigError, match="not 'holding'"):
        RelationPredicate("holding")


# -- holding / opened ----------------------------------------------------------------------------


def test_without_vlm_the_sensor_answers():
    plugin = SensedOrVisionPredicate("holding")
    assert isinstance(plugin, Predicate)
    fact = plugin.evaluate(observation(), ("paper_box",), PredicateContext())
    assert (fact.value, fact.source) == (True, "world-sensor:gripper")
    assert fact.evidence["force"] == 3.5
    opened = SensedOrVisionPredicate("opened").evaluate(
        observation(), ("drawer",), PredicateContext()
    )
    assert (opened.value, opened.source) == (False, "world-sensor:joint-encoder")


def test_no_sensor_reading_is_false_and_says_so():
    fact = SensedOrVisionPredicate("holding").evaluate(
        observation(holding=None), ("paper_box",), PredicateContext()
    )
    assert (fact.value, fact.source) == (False, "world-sensor:none")
    assert fact.evidence["note"] == "no sensor reading"


def test_vlm_without_a_frame_falls_back_to_the_sensor_and_records_why():
    vlm = make_backend("scripted", replies=["False"])
    ctx = PredicateContext(vlm=vlm)
    fact = SensedOrVisionPredicate("holding").evaluate(observation(), ("paper_box",), ctx)
    assert (fact.value, fact.source) == (True, "world-sensor:gripper")
    assert fact.evidence["vlm_skipped"] == "the observation has no camera frame"
    assert vlm.calls == []  # the VLM is not asked without an image
    named = sense_or_ask(observation(frame=True), [Atom("holding", ("paper_box",))], vlm=vlm,
                         camera="wrist")  # fmt: skip
    assert "no camera frame named 'wrist'" in named.facts[0].evidence["vlm_skipped"]
    assert named.calls == 0


def test_vlm_with_a_frame_answers_from_the_image():
    vlm = make_backend("scripted", replies=["False.", "true"])
    atoms = [Atom("holding", ("paper_box",)), Atom("opened", ("drawer",))]
    batch = sense_or_ask(observation(frame=True), atoms, vlm=vlm)
    holding, opened = batch.facts
    assert (holding.value, holding.source) == (False, "vlm")  # the VLM overrides the gripper
    assert (opened.value, opened.source) == (True, "vlm")
    assert holding.evidence["answer"] == "False." and 0 < holding.evidence["p_answer"] <= 1
    assert holding.evidence["camera"] == "head"
    assert batch.calls == 2 and len(batch.completion_groups()) == 2
    first, second = (c.prompt[0] for c in vlm.calls)
    assert first.image is not None and first.image.startswith(b"\x89PNG")
    assert "holding the paper box" in first.content and "True or False" in first.content
    assert "Is the drawer in the image open?" in second.content


def test_unparseable_vlm_answer_is_recorded_and_the_sensor_used():
    vlm = make_backend("scripted", replies=["I see a box"])
    ctx = PredicateContext(vlm=vlm)
    obs = observation(frame=True)
    fact = SensedOrVisionPredicate("holding").evaluate(obs, ("paper_box",), ctx)
    assert (fact.value, fact.source) == (True, "world-sensor:gripper")
    assert fact.evidence["vlm_answer"] == "I see a box"
    assert "cannot read" in fact.evidence["vlm_error"]


def test_failing_vlm_is_recorded_and_the_sensor_used():
    class BlindVLM(ScriptedBackend):
        def generate(self, prompt, **kwargs):
            raise BackendError("this model cannot read images")

    fact = sense_or_ask(observation(frame=True), [Atom("holding", ("paper_box",))],
                        vlm=BlindVLM()).facts[0]  # fmt: skip
    assert fact.source == "world-sensor:gripper"
    assert fact.evidence["vlm_error"] == "this model cannot read images"


@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("True", True),
        ("true.", True),
        (" **False**", False),
        ("false, the drawer is shut", False),
        ("Yes", True),
        ("no", False),
        ("Truely", None),
        ("It is open", None),
        ("", None),
    ],
)
def test_parse_truth(text, value):
    assert parse_truth(text) is value


def test_sensed_predicates_of_a_domain_of_ones_own_come_from_the_sensor():
    # a VLM question exists for holding/opened only; any other sensed predicate is read from
    # the robot's sensor percept (here: none, so false from "none")
    fact = SensedOrVisionPredicate("carrying").evaluate(
        observation(), ("paper_box",), PredicateContext(vlm=object())
    )
    assert fact.value is False and fact.source == "world-sensor:none"
    with pytest.raises(ConfigError, match="holding x"):
        sense_or_ask(observation(), [ON_BOX_TABLE])


def test_yes_no_predicate_asks_the_llm_about_its_english_reading():
    from ialp.augment.promptable import YesNoPredicate

    be = ScriptedBackend([], logprobs={"yes": -0.2, "no": -2.0})
    fact = YesNoPredicate("dirty", "{0} is dirty").evaluate(
        observation(), ("paper_box",), PredicateContext("Wash the box.", [], backend=be)
    )
    assert fact.value is True and fact.source == "llm"
    assert fact.evidence["question"] == "the paper box is dirty" and fact.confidence > 0.8
    assert "Is this true now: the paper box is dirty?" in be.calls[0].prompt[0].content
    with pytest.raises(ConfigError, match="needs an LLM"):
        YesNoPredicate("dirty").evaluate(observation(), ("paper_box",), PredicateContext())


# -- integration: the real SmolLM2 --------------------------------------------------------------


@pytest.mark.integration
def test_relations_with_smollm2_share_the_cached_prefix(smollm2):  # noqa: F811
    atoms = [ON_BOX_TABLE, IN_BOX_TABLE, ON_BOX_BLACK, Atom("in", ("paper_box", "drawer"))]
    batch = ask_relations(smollm2, TASK.instruction, HISTORY, atoms)
    assert batch.calls == 3  # three pairs
    for fact in batch.facts:
        assert fact.source == "llm" and fact.evidence["method"] == "score"
        assert math.isclose(sum(fact.evidence["p"].values()), 1.0, abs_tol=1e-9)
        assert fact.value == (fact.evidence["answer"] == fact.atom.predicate)
    first, second, third = (g[0] for g in batch.completion_groups())
    # the instruction and history are evaluated once; later pairs reuse them from the cache
    assert second.cached_tokens > first.prefix_tokens // 2
    assert third.cached_tokens >= second.cached_tokens - 5
