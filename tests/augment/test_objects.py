"""Object extraction: the prompt, the JSON validation, the grammar and grounding."""

from __future__ import annotations

import json

import pytest
from augment_fixtures import minilm, smollm2  # noqa: F401  (fixtures)

from ialp.augment.embed import ExactEmbedder
from ialp.augment.matching import ObjectMatcher
from ialp.augment.objects import (
    EXAMPLE,
    OBJECT_KEYS,
    ExtractedObjects,
    extract_objects,
    ground_objects,
    object_grammar,
    parse_extraction,
)
from ialp.errors import ConfigError
from ialp.llm import make_backend
from ialp.tasks import get_task

TASKS = ("place_box", "take_jacket", "take_pillbox", "insert_book", "lift_bucket")
INSTRUCTION = get_task("place_box").instruction
GOOD = (
    '{"object_name": "paper_box", "related_object_name": "wooden_table", '
    '"other_object_names": ["black_table"]}'
)


def test_valid_answer_is_parsed_and_the_call_is_recorded():
    llm = make_backend("scripted", replies=[GOOD])
    result = extract_objects(llm, INSTRUCTION)
    assert result.ok and result.error is None
    assert result.objects == ExtractedObjects("paper_box", "wooden_table", ("black_table",))
    assert result.names() == ("paper_box", "wooden_table", "black_table")
    assert result.text == GOOD
    assert len(result.completions) == 1 and result.completions[0].text == GOOD
    [call] = llm.calls
    assert call.kwargs["grammar"] == object_grammar()
    assert call.kwargs["temperature"] == 0.0 and call.kwargs["seed"] == 0
    # the prompt: rules with the worked example, its answer as the assistant, then the task
    roles = [m.role for m in call.prompt]
    assert roles == ["user", "assistant", "user"]
    assert EXAMPLE[0] in call.prompt[0].content and "_" in call.prompt[0].content
    assert call.prompt[1].content == EXAMPLE[1]
    assert call.prompt[2].content.endswith(INSTRUCTION)
    assert json.loads(result.to_dict()["completions"][0]["text"]) == json.loads(GOOD)


def test_unconstrained_sends_no_grammar():
    llm = make_backend("scripted", replies=[GOOD])
    result = extract_objects(llm, INSTRUCTION, constrained=False, seed=7)
    assert result.ok and not result.constrained
    assert llm.calls[0].kwargs["grammar"] is None and llm.calls[0].kwargs["seed"] == 7


@pytest.mark.parametrize(
    ("text", "error"),
    [
        ("The paper box and the table.", "not JSON"),
        ("", "empty"),
        ('["paper_box"]', "JSON list, not an object"),
        ('{"object_name": "paper_box", "other_object_names": []}', "missing key(s) related"),
        (
            '{"object_name": "a", "related_object_name": "", "other_object_names": [], "x": 1}',
            "unknown key(s) x",
        ),
        (
            '{"object_name": "", "related_object_name": "", "other_object_names": []}',
            '"object_name" is empty',
        ),
        (
            '{"object_name": 3, "related_object_name": "", "other_object_names": []}',
            "must be a string",
        ),
        (
            '{"object_name": "box!", "related_object_name": "", "other_object_names": []}',
            "not an object name",
        ),
        (
            '{"object_name": "box", "related_object_name": "", "other_object_names": "table"}',
            "must be a list",
        ),
        (
            '{"object_name": "box", "related_object_name": "", "other_object_names": [""]}',
            "other_object_names[0]",
        ),
    ],
)
def test_invalid_answer_is_an_explicit_result_with_the_raw_text(text, error):
    llm = make_backend("scripted", replies=[text or " "])
    result = extract_objects(llm, INSTRUCTION)
    assert not result.ok and result.objects is None
    assert error in result.error
    assert result.text == (text or " ")
    assert result.names() == ()
    assert len(result.completions) == 1


def test_cut_off_answer_says_so():
    llm = make_backend("scripted", replies=[GOOD])
    result = extract_objects(llm, INSTRUCTION, max_tokens=5)
    assert not result.ok
    assert result.error.startswith("cut off at the token limit")


def test_names_are_normalised_and_wrappers_tolerated():
    text = (
        'Here it is:\n```json\n{"object_name": "Paper Box", "related_object_name": null, '
        '"other_object_names": ["black-table", "Black Table"]}\n```'
    )
    parsed = parse_extraction(text)
    assert parsed == ExtractedObjects("paper_box", "", ("black_table",))
    assert parsed.names() == ("paper_box", "black_table")


def test_grammar_has_exactly_the_answer_shape():
    g = object_grammar()
    root = next(line for line in g.splitlines() if line.startswith("root ::="))
    for key in OBJECT_KEYS:
        assert f'\\"{key}\\": ' in root
    assert "{0,4}" in root  # at most five other objects
    assert "[a-z0-9_]{0,23}" in g
    no_others = object_grammar(max_other=0).splitlines()[0]
    assert no_others.endswith('[" "]}"')  # the list is always empty
    with pytest.raises(ConfigError):
        object_grammar(max_other=-1)


def test_empty_instruction_is_rejected():
    with pytest.raises(ConfigError, match="instruction"):
        extract_objects(make_backend("scripted", replies=[GOOD]), "  ")


def test_ground_objects_maps_roles_and_records_misses():
    task = get_task("take_jacket")
    extracted = ExtractedObjects("blue_jacket", "cloth_hanger", ("door", "blue_jacket"))
    grounded = ground_objects(extracted, task.objects, ObjectMatcher(ExactEmbedder()))
    names = {o.name: o for o in task.objects}
    assert grounded.object == names["blue_jacket"]
    assert grounded.related is None  # exact matching cannot know cloth_hanger = coat_stand
    assert grounded.others == (names["door"], names["blue_jacket"])
    assert grounded.objects == (names["blue_jacket"], names["door"])
    assert [m.query for m in grounded.unmatched] == ["cloth_hanger"]
    assert grounded.to_dict()["matches"][1]["object"] is None


def test_ground_objects_refuses_a_failed_extraction():
    llm = make_backend("scripted", replies=["nope"])
    failed = extract_objects(llm, INSTRUCTION)
    with pytest.raises(ConfigError, match=r"check extraction\.ok"):
        ground_objects(failed, get_task("place_box").objects, ObjectMatcher(ExactEmbedder()))


# -- integration: the real SmolLM2 and all-MiniLM-L6-v2 ---------------------------------------


@pytest.mark.integration
@pytest.mark.parametrize("task_name", TASKS)
def test_constrained_extraction_is_always_valid_json(smollm2, task_name):  # noqa: F811
    task = get_task(task_name)
    result = extract_objects(smollm2, task.instruction)
    assert result.ok, (result.error, result.text)
    data = json.loads(result.text)  # the raw text itself is JSON, not only after repairs
    assert set(data) == set(OBJECT_KEYS)
    assert result.completions[0].complete
    assert result.objects.object_name


@pytest.mark.integration
def test_ground_objects_with_minilm(minilm):  # noqa: F811
    task = get_task("take_pillbox")
    extracted = ExtractedObjects("pill_box", "drawer", ("me",))
    grounded = ground_objects(extracted, task.objects, minilm)
    assert [o.name for o in grounded.objects] == ["pill_box", "drawer", "user"]
    assert grounded.unmatched == ()
