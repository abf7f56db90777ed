"""The PDDL parser: what it accepts, and the error messages for malformed domains/problems."""

from __future__ import annotations

import logging
import textwrap

import pytest

from ialp.errors import DomainError, IalpError, ParseError
from ialp.pddl import (
    Atom,
    Param,
    Semantics,
    TypedObject,
    load_domain,
    load_problem,
    parse_domain,
    parse_problem,
)
from ialp.pddl.parser import parse_sexpr

# A small domain; tests break it in one place each. Line numbers matter: keep the layout.
BASE = textwrap.dedent(
    """\
    (define (domain tiny)
      (:requirements :strips :typing :negative-preconditions)
      (:types box table - thing)
      (:predicates
        (on ?b - box ?t - table)
        (clear ?t - table)
        (held ?b - box))
      (:action put
        :parameters (?b - box ?t - table)
        :precondition (and (held ?b) (clear ?t))
        :effect (and (on ?b ?t) (not (held ?b)) (not (clear ?t)))))
    """
)
#      line 10 is the precondition of put, line 11 its effect


def parse(text: str, source: str = "tiny.pddl"):
    return parse_domain(text, source=source)


def expect(text: str, pattern: str, line: int | None = None) -> ParseError:
    with pytest.raises(ParseError, match=pattern) as e:
        parse(text)
    assert isinstance(e.value, IalpError)
    assert e.value.source == "tiny.pddl"
    assert str(e.value).startswith("tiny.pddl:")
    if line is not None:
        assert e.value.line == line, str(e.value)
        assert str(e.value).startswith(f"tiny.pddl:{line}: ")
    return e.value


def test_the_base_domain_parses():
    d = parse(BASE)
    assert d.name == "tiny"
    assert d.types == {"box": "thing", "table": "thing", "thing": "object"}
    assert d.predicates["on"] == (Param("?b", "box"), Param("?t", "table"))
    assert set(d.actions) == {"put"}
    assert d.source == "tiny.pddl" and d.text == BASE


def test_unbalanced_close_paren_names_its_line():
    bad = BASE.replace("(held ?b) (clear ?t))", "(held ?b)) (clear ?t))")
    expect(bad, r"unbalanced '\)'", line=11)


def test_unclosed_paren_names_the_line_of_the_open_one():
    bad = BASE.rstrip().removesuffix(")")  # the define is never closed
    expect(bad, r"1 unclosed '\(' \(the last one opened here\)", line=1)
    bad = BASE.replace("  (:action put", "  (:action put (")
    assert bad != BASE
    err = expect(bad, r"1 unclosed '\('")
    assert err.line == 1  # every ')' after line 8 closes one level too early


def test_unknown_type_with_did_you_mean():
    bad = BASE.replace("(?b - box ?t - table)", "(?b - box ?t - tabel)")
    expect(bad, r"unknown type 'tabel'; did you mean 'table'\?", line=9)
    bad = BASE.replace("(clear ?t - table)", "(clear ?t - surface)")
    expect(bad, r"unknown type 'surface'; accepted: box, object, table, thing", line=6)


def test_unknown_predicate_with_did_you_mean():
    bad = BASE.replace("(and (held ?b) (clear ?t))", "(and (hold ?b) (clear ?t))")
    expect(bad, r"action put: unknown predicate 'hold'; did you mean 'held'\?", line=10)
    bad = BASE.replace("(on ?b ?t) (not", "(onto ?b ?t) (not")
    expect(bad, r"action put: unknown predicate 'onto'; did you mean 'on'\?", line=11)


def test_wrong_arity():
    bad = BASE.replace("(and (held ?b) (clear ?t))", "(and (held ?b ?t) (clear ?t))")
    expect(bad, r"predicate held takes 1 argument\(s\) \(\?b - box\), got 2", line=10)
    bad = BASE.replace("(on ?b ?t) (not", "(on ?b) (not")
    expect(bad, r"predicate on takes 2 argument\(s\) \(\?b - box \?t - table\), got 1", line=11)


def test_wrong_argument_type():
    bad = BASE.replace("(and (held ?b) (clear ?t))", "(and (held ?t) (clear ?t))")
    expect(bad, r"\?t is of type table but predicate held needs type box for \?b", line=10)


def test_undeclared_variable_like_the_papers_place_action():
    # the paper's `place` declares ?pla but tests (at ?place)
    bad = BASE.replace("(and (held ?b) (clear ?t))", "(and (held ?b) (clear ?place))")
    expect(bad, r"action put: variable \?place is not declared; declared: \?b, \?t", line=10)


def test_nested_predicates_section_like_the_papers_erratum():
    bad = BASE.replace(
        "  (:predicates\n    (on ?b - box ?t - table)\n"
        "    (clear ?t - table)\n    (held ?b - box))",
        "  (:predicates (:predicates\n    (on ?b - box ?t - table)\n    (clear ?t - table)\n"
        "    (held ?b - box)))",
    )
    assert bad != BASE
    expect(bad, r"unexpected :predicates inside :predicates \(nested section\?\)", line=4)


def test_durative_actions_and_other_unsupported_sections_are_rejected():
    durative = BASE.replace(
        "  (:action put",
        "  (:durative-action wait :parameters () :duration (= ?duration 1)\n"
        "    :condition (and) :effect (and))\n  (:action put",
    )
    expect(durative, r":durative-action is not supported; accepted: :action", line=8)
    derived = BASE.replace(
        "  (:action put", "  (:derived (clear ?t - table) (and))\n  (:action put"
    )
    expect(derived, r":derived is not supported", line=8)
    numeric = BASE.replace("  (:predicates", "  (:functions (fuel))\n  (:predicates")
    expect(numeric, r"numeric :functions are not supported", line=4)
    effect = BASE.replace("(not (clear ?t))))", "(not (clear ?t)) (increase (fuel) 1)))")
    expect(effect, r"numeric effect \(increase \.\.\.\) is not supported", line=11)
    unknown = BASE.replace("  (:predicates", "  (:axioms)\n  (:predicates")
    expect(unknown, r"unknown section :axioms; accepted: :requirements, :types", line=4)


def test_other_malformations():
    expect(BASE.replace(":strips", ":strips :teleport"), r"unknown requirement :teleport", 2)
    expect(
        BASE.replace("(held ?b - box))", "(held ?b - box) (clear ?t - table))"),
        r"predicate clear is declared twice",
        7,
    )
    expect(
        BASE.replace("(?b - box ?t - table)", "(?b - box ?b - table)"),
        r"parameter \?b is declared twice",
        9,
    )
    expect(
        BASE.replace("(on ?b - box ?t - table)", "(on b - box ?t - table)"),
        r"predicate on: argument b must start with '\?'",
        5,
    )
    expect(
        BASE.replace(":parameters (?b - box ?t - table)", ":params (?b - box ?t - table)"),
        r"action put: unexpected :params; accepted: :parameters, :precondition, :effect",
        9,
    )
    expect(
        BASE.replace("(not (held ?b))", "(or (held ?b))"),
        r"\(or \.\.\.\) is not allowed in an effect",
        11,
    )
    expect(BASE + BASE, r"expected exactly one \(define \(domain NAME\) \.\.\.\) form", 12)
    expect("(define (problem p))", r"expected \(domain NAME\) after define")
    expect("(domain x)", r"expected \(define \(domain NAME\) \.\.\.\)", 1)
    expect("", r"expected exactly one \(define")
    twice = BASE.replace("  (:action put", "  (:action put :parameters ())\n  (:action put")
    expect(twice, r"action put is defined twice", 9)


def test_a_type_cycle_is_a_domain_error():
    with pytest.raises(DomainError, match="cycle"):
        parse(BASE.replace("(:types box table - thing)", "(:types box - thing thing - box)"))


def test_pddl_is_case_insensitive_and_sections_may_come_in_any_order():
    shuffled = textwrap.dedent(
        """\
        (DEFINE (DOMAIN Tiny)
          (:ACTION put
            :PARAMETERS (?B - Box ?T - Table)
            :PRECONDITION (AND (Held ?B) (Clear ?T))
            :EFFECT (AND (On ?B ?T) (NOT (Held ?B)) (NOT (Clear ?T))))
          (:PREDICATES (On ?B - Box ?T - Table) (Clear ?T - Table) (Held ?B - Box))
          (:TYPES Box Table - Thing)
          (:REQUIREMENTS :STRIPS :TYPING :NEGATIVE-PRECONDITIONS))
        """
    )
    assert parse(shuffled) == parse(BASE)


def test_undeclared_requirements_are_warned_about(caplog):
    text = BASE.replace(" :negative-preconditions", "").replace(
        "(and (held ?b) (clear ?t))", "(and (held ?b) (or (clear ?t) (not (clear ?t))))"
    )
    with caplog.at_level(logging.WARNING, logger="ialp.pddl.parser"):
        parse(text)
    msgs = " ".join(r.getMessage() for r in caplog.records)
    assert ":disjunctive-preconditions" in msgs and ":negative-preconditions" in msgs


def test_action_costs_are_accepted_and_ignored():
    text = BASE.replace(":negative-preconditions", ":negative-preconditions :action-costs")
    text = text.replace("  (:predicates", "  (:functions (total-cost))\n  (:predicates")
    text = text.replace("(not (clear ?t))))", "(not (clear ?t)) (increase (total-cost) 1)))")
    assert parse(text).actions == parse(BASE).actions


def test_sexpr_reader_tracks_lines_and_lower_cases():
    forms = parse_sexpr("; comment\n(A\n  (B c)) ; more\n")
    assert forms == [["a", ["b", "c"]]]
    assert forms[0].line == 2 and forms[0][1].line == 3


# --- problems ---------------------------------------------------------------------------------

PROBLEM = textwrap.dedent(
    """\
    (define (problem p1)
      (:domain tiny)
      (:objects b1 b2 - box t1 - table)
      (:init (held b1) (clear t1) (not (held b2)))
      (:goal (on b1 t1)))
    """
)


def test_a_problem_parses_against_its_domain():
    d = parse(BASE)
    p = parse_problem(PROBLEM, d, source="p1.pddl")
    assert p.name == "p1" and p.domain_name == "tiny"
    assert set(p.objects) == {
        TypedObject("b1", "box"),
        TypedObject("b2", "box"),
        TypedObject("t1", "table"),
    }
    assert set(p.init.atoms) == {Atom("held", ("b1",)), Atom("clear", ("t1",))}
    assert p.goal == Atom("on", ("b1", "t1"))
    sem = Semantics(d, p.objects)
    assert [str(a) for a in sem.applicable_actions(p.init)] == ["(put b1 t1)"]


@pytest.mark.parametrize(
    ("old", "new", "message", "line"),
    [
        (
            "(:domain tiny)",
            "(:domain other)",
            r"problem is for domain 'other' but the domain is 'tiny'",
            2,
        ),
        ("t1 - table)", "t1 - tabel)", r"unknown type 'tabel'; did you mean 'table'\?", 3),
        ("(clear t1)", "(clear tt1)", r":init: unknown object 'tt1'; did you mean 't1'\?", 4),
        ("(clear t1)", "(clear b1)", r"b1 is of type box but predicate clear needs type table", 4),
        ("(clear t1)", "(clean t1)", r"unknown predicate 'clean'; did you mean 'clear'\?", 4),
        ("(on b1 t1)", "(on b1)", r":goal: predicate on takes 2 argument", 5),
        (
            "(:goal (on b1 t1))",
            "(:goal (on b1 t1) (held b1))",
            r"\(:goal FORMULA\) takes one formula",
            5,
        ),
        (
            "b1 b2 - box",
            "b1 b2 - box b1 - table",
            r"object b1 is declared twice with different types",
            3,
        ),
        ("(:domain tiny)", "(:domain tiny) (:constraints)", r"unknown section :constraints", 2),
        ("(held b1)", "(= (fuel) 3)", r"numeric facts in :init are not supported", 4),
    ],
)
def test_problem_errors(old, new, message, line):
    d = parse(BASE)
    bad = PROBLEM.replace(old, new)
    assert bad != PROBLEM
    with pytest.raises(ParseError, match=message) as e:
        parse_problem(bad, d, source="p1.pddl")
    assert e.value.line == line and str(e.value).startswith(f"p1.pddl:{line}: ")


# --- files on disk ----------------------------------------------------------------------------


def test_a_users_own_domain_and_problem_load_from_disk(tmp_path):
    (tmp_path / "tiny.pddl").write_text(BASE, encoding="utf-8")
    (tmp_path / "p1.pddl").write_text(PROBLEM, encoding="utf-8")
    d = load_domain(tmp_path / "tiny.pddl")
    assert d == parse(BASE)
    assert d.source == str(tmp_path / "tiny.pddl")
    p = load_problem(str(tmp_path / "p1.pddl"), d)
    assert p.source == str(tmp_path / "p1.pddl")
    assert (
        Semantics(d, p.objects).apply(
            p.init, Semantics(d, p.objects).ground_actions[0], check=False
        )
        is not None
    )


def test_errors_in_a_file_name_the_file_and_line(tmp_path):
    path = tmp_path / "broken.pddl"
    path.write_text(BASE.replace("(clear ?t))", "(clera ?t))"), encoding="utf-8")
    with pytest.raises(ParseError) as e:
        load_domain(path)
    assert str(e.value).startswith(f"{path}:10: ")
    assert "did you mean 'clear'" in str(e.value)


def test_a_missing_file_is_a_domain_error(tmp_path):
    with pytest.raises(DomainError, match=r"cannot read domain file .*nothere\.pddl"):
        load_domain(tmp_path / "nothere.pddl")
    with pytest.raises(DomainError, match=r"cannot read problem file"):
        load_problem(tmp_path / "nothere.pddl", parse(BASE))
