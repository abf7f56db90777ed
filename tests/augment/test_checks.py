"""Check selection: the LLM's list of atoms (valid kept, invalid recorded) and the default."""

from __future__ import annotations

import pytest
from augment_fixtures import smollm2  # noqa: F401  (fixture)

from ialp.augment.checks import (
    check_grammar,
    check_prompt,
    default_checks,
    parse_checks,
    select_checks,
)
from ialp.augment.embed import ExactEmbedder
from ialp.augment.matching import ObjectMatcher
from ialp.augment.objects import ExtractedObjects, extract_objects, ground_objects
from ialp.errors import ConfigError, UnknownNameError
from ialp.llm import make_backend
from ialp.pddl import Atom, room_domain
from ialp.tasks import get_task

DOMAIN = room_domain()
TASK = get_task("place_box")
ALL = {o.name: o for o in TASK.objects}
OBJECTS = tuple(ALL[n] for n in ("paper_box", "wooden_table", "black_table"))


def atom(text: str) -> Atom:
    name, *args = text.strip("()").split()
    return Atom(name, tuple(args))


def test_valid_atoms_are_kept_and_invalid_lines_recorded_with_reasons():
    answer = "\n".join(
        [
            "(on paper_box wooden_table)",
            "(holding robot paper_box)",  # the paper's erratum: holding has one argument
            "(at kitchen)",
            "(on paper_box)",
            "(opened black_table)",
            "(graspable paper_box) (reachable paper_box)",
            "- (detected paper_box)",
            "at(black_table)",
            "placeable(black_table).",
            "I think these are enough.",
            "(clean paper_box)",
            "(not (holding paper_box))",
            "(on paper_box wooden_table)",
        ]
    )
    atoms, invalid = parse_checks(answer, DOMAIN, OBJECTS)
    assert atoms == tuple(
        atom(a)
        for a in (
            "(on paper_box wooden_table)",
            "(graspable paper_box)",
            "(reachable paper_box)",
            "(detected paper_box)",
            "(at black_table)",
            "(placeable black_table)",
        )
    )
    reasons = {i.text: i.reason for i in invalid}
    assert "holding takes 1 argument(s)" in reasons["(holding robot paper_box)"]
    assert "unknown object 'kitchen'" in reasons["(at kitchen)"]
    assert "on takes 2 argument(s)" in reasons["(on paper_box)"]
    assert "needs type openable" in reasons["(opened black_table)"]
    assert reasons["I think these are enough."].startswith("not an atom")
    assert "unknown predicate 'clean'" in reasons["(clean paper_box)"]
    assert reasons["(not (holding paper_box))"].startswith("not an atom")
    assert [i.line for i in invalid] == [2, 3, 4, 5, 10, 11, 12]


def test_fences_and_blank_lines_are_not_answers():
    atoms, invalid = parse_checks('```\n"""\n(at paper_box)\n\n...\n"""\n```', DOMAIN, OBJECTS)
    assert atoms == (atom("(at paper_box)"),) and invalid == ()


def test_select_checks_records_everything():
    reply = "(at paper_box)\n(find black_table)\n(flies paper_box)"
    llm = make_backend("scripted", replies=[reply])
    sel = select_checks(llm, TASK.instruction, DOMAIN, OBJECTS)
    assert sel.atoms == (atom("(at paper_box)"), atom("(find black_table)"))
    assert [i.text for i in sel.invalid] == ["(flies paper_box)"]
    assert sel.text == reply and sel.issue is None and sel.ok
    assert len(sel.completions) == 1
    [call] = llm.calls
    assert call.kwargs["grammar"] is None
    d = sel.to_dict()
    assert d["atoms"] == ["(at paper_box)", "(find black_table)"]
    assert d["invalid"][0]["reason"].startswith("unknown predicate 'flies'")


def test_cut_off_last_line_is_recorded_as_such():
    reply = "(at paper_box)\n(find black_table)\n(detected paper_box)"
    llm = make_backend("scripted", replies=[reply])
    sel = select_checks(llm, TASK.instruction, DOMAIN, OBJECTS, max_tokens=10)
    assert sel.issue.startswith("cut off")
    assert sel.atoms == (atom("(at paper_box)"), atom("(find black_table)"))
    assert [(i.reason, i.line) for i in sel.invalid] == [("cut off at the token limit", 3)]


def test_prompt_lists_instruction_objects_predicates_and_actions():
    [msg] = check_prompt(TASK.instruction, DOMAIN, OBJECTS)
    text = msg.content
    assert f"Instruction: {TASK.instruction}" in text
    assert "paper_box (portable), wooden_table (surface), black_table (surface)" in text
    assert "(holding ?obj - locatable)" in text
    assert "(place ?obj - portable ?pla - surface) needs (and" in text
    assert "(stop)" in text and "(stop) needs" not in text
    assert "(on cup table)" in text


def test_constrained_selection_uses_a_line_grammar():
    llm = make_backend("scripted", replies=["(at paper_box)"])
    sel = select_checks(llm, TASK.instruction, DOMAIN, OBJECTS, constrained=True, max_lines=3)
    g = llm.calls[0].kwargs["grammar"]
    assert g == check_grammar(DOMAIN, OBJECTS, max_lines=3)
    assert g.startswith('root ::= atom ("\\n" atom){0,2}')
    assert '"(opened"' not in g  # no openable object among these three
    assert sel.constrained and sel.atoms == (atom("(at paper_box)"),)


def test_bad_inputs():
    llm = make_backend("scripted", replies=["(at paper_box)"])
    with pytest.raises(ConfigError, match="objects"):
        select_checks(llm, TASK.instruction, DOMAIN, ())
    with pytest.raises(ConfigError, match="instruction"):
        select_checks(llm, "", DOMAIN, OBJECTS)
    with pytest.raises(ConfigError, match="max_lines"):
        check_grammar(DOMAIN, OBJECTS, max_lines=0)


# -- default checks ------------------------------------------------------------------------------


def grounded(task_name: str, extracted: ExtractedObjects):
    task = get_task(task_name)
    return ground_objects(extracted, task.objects, ObjectMatcher(ExactEmbedder()))


def test_default_checks_for_place_box():
    roles = grounded("place_box", ExtractedObjects("paper_box", "wooden_table", ("black_table",)))
    checks = default_checks(DOMAIN, roles.objects, roles)
    grounding = [
        Atom(p, (o,))
        for p in DOMAIN.with_role("grounding")
        for o in ("paper_box", "wooden_table", "black_table")
    ]
    assert checks == (
        *grounding,
        atom("(on paper_box wooden_table)"),
        atom("(in paper_box wooden_table)"),
        atom("(on paper_box black_table)"),
        atom("(in paper_box black_table)"),
        atom("(holding paper_box)"),
    )
    assert default_checks(DOMAIN, roles.objects, roles) == checks  # deterministic
    only = default_checks(DOMAIN, roles.objects, roles, grounding_only=True)
    assert only == tuple(grounding)


def test_default_checks_open_only_what_can_be_opened():
    roles = grounded("take_pillbox", ExtractedObjects("pill_box", "drawer", ("user",)))
    checks = default_checks(DOMAIN, roles.objects, roles)
    opened = [a for a in checks if a.predicate == "opened"]
    assert opened == [atom("(opened drawer)")]
    assert atom("(in pill_box drawer)") in checks and atom("(on pill_box user)") in checks
    assert atom("(holding pill_box)") in checks
    assert not any(a.predicate == "holding" and a.args != ("pill_box",) for a in checks)


def test_default_checks_from_a_raw_extraction_use_equal_names_only():
    task = get_task("take_jacket")
    llm = make_backend(
        "scripted",
        replies=[
            '{"object_name": "blue_jacket", "related_object_name": "cloth_hanger", '
            '"other_object_names": ["door"]}'
        ],
    )
    extraction = extract_objects(llm, task.instruction)
    objs = tuple(o for o in task.objects if o.name in ("blue_jacket", "coat_stand", "door"))
    checks = default_checks(DOMAIN, objs, extraction)
    assert atom("(on blue_jacket door)") in checks
    assert atom("(on blue_jacket coat_stand)") not in checks  # needs the matcher's roles
    assert atom("(opened door)") in checks


def test_default_checks_rejects_unknown_inputs():
    with pytest.raises(ConfigError, match="TaskObjects"):
        default_checks(DOMAIN, OBJECTS, {"object_name": "paper_box"})
    roles = grounded("place_box", ExtractedObjects("paper_box", "", ()))
    with pytest.raises(UnknownNameError, match="predicate"):
        default_checks(DOMAIN, OBJECTS, roles, grounding=["seen"])


# -- integration: the real SmolLM2 ------------------------------------------------------------


@pytest.mark.integration
def test_constrained_selection_with_smollm2_gives_only_valid_atoms(smollm2):  # noqa: F811
    sel = select_checks(
        smollm2, TASK.instruction, DOMAIN, OBJECTS, constrained=True, max_lines=3, max_tokens=64
    )
    assert sel.issue is None, sel.text
    assert sel.invalid == ()
    assert 1 <= len(sel.atoms) <= 3
    assert all(set(a.args) <= {o.name for o in OBJECTS} for a in sel.atoms)
