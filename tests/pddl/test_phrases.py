"""Phrase entries of a domain's metadata file: parsed, and every mistake named."""

from __future__ import annotations

import pytest

from ialp.errors import DomainError
from ialp.pddl import room_domain
from ialp.pddl.phrases import parse_phrases

PREDS = {"on": 2, "holding": 1, "opened": 1}


def test_the_room_domain_ships_phrases_of_both_kinds():
    d = room_domain()
    kinds = {p.kind for p in d.phrases}
    assert kinds == {"asks", "states"} and len(d.phrases) > 20


def test_a_pattern_is_words_alternatives_optionals_and_slots():
    (p,) = parse_phrases(
        [{"asks": ["pick|grab up? {x}"], "means": "(holding ?x)"}], PREDS, source="f"
    )
    assert [str(e) for e in p.elements] == ["pick|grab", "up?", "{x}"]
    assert p.instantiate({"x": "cup"}) == ("(holding cup)",)


@pytest.mark.parametrize(
    ("entry", "match"),
    [
        ({"asks": ["put {x}"], "means": "(onn ?x ?x)"}, "not a predicate.*did you mean 'on'"),
        ({"asks": ["put {x}"], "means": "(on ?x)"}, "takes 2 argument"),
        ({"asks": ["put {x}"], "means": "(on ?x ?y)"}, r"\?y, which pattern"),
        ({"asks": ["put it"], "means": "(holding ?x)"}, "no {slot}"),
        ({"asks": ["{x}"], "means": "(holding ?x)"}, "needs a word"),
        ({"asks": ["put {x} {x}"], "means": "(holding ?x)"}, "slot twice"),
        ({"asks": ["put! {x}"], "means": "(holding ?x)"}, "is not a word"),
        ({"asks": ["put {x}"], "states": ["{x}"], "means": "(holding ?x)"}, "exactly one"),
        ({"asks": [], "means": "(holding ?x)"}, "non-empty list"),
        ({"asks": ["put {x}"]}, "means must be"),
        ({"asks": ["put {x}"], "means": "(holding ?x)", "say": 1}, "unknown field.*say"),
    ],
)
def test_mistakes_name_the_entry_and_what_is_accepted(entry, match):
    with pytest.raises(DomainError, match=match):
        parse_phrases([entry], PREDS, source="room.roles.toml")


def test_phrase_must_be_an_array_of_tables():
    with pytest.raises(DomainError, match=r"\[\[phrase\]\]"):
        parse_phrases({"asks": []}, PREDS)


def test_a_now_variable_needs_no_slot():
    # "leave {x} where it is": ?now is whatever the robot believes it is on now
    (p,) = parse_phrases(
        [{"asks": ["leave {x} where"], "means": "(on ?x ?now)"}], PREDS, source="f"
    )
    assert p.instantiate({"x": "cup"}) == ("(on cup ?now)",)
