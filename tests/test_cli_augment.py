"""``ialp augment``: the first step's augmented problem with the embedded model (integration:
real llama.cpp + SmolLM2 and MiniLM), and odd instructions answered without a traceback."""

from __future__ import annotations

import pytest

from ialp.cli import main

pytestmark = pytest.mark.integration


def test_augment_prints_the_reading_the_goal_and_the_facts_with_their_sources(capsys):
    assert main(["augment", "take_pillbox"]) == 0
    out = capsys.readouterr().out
    assert "goal: (and (holding pill_box) (at user))" in out
    assert "states (clause 0)" in out and "(in pill_box drawer)" in out
    assert "instruction" in out and "perception:" in out  # fact sources
    assert "(:init" in out and "(:goal" in out


@pytest.mark.parametrize(
    ("instruction", "rc", "says"),
    [
        ("", 2, "--instruction is empty"),
        ("Put the book on the shelf. " * 400, 1, "at most 2,000"),
        ("Pon la caja de papel en la mesa negra.", 1, "names nothing the robot can see"),
        ("Put the banana on the white table.", 1, "'banana'"),
        ("Close the drawer.", 0, "goal: (not (opened drawer))"),
    ],
)
def test_odd_instructions_get_a_message_or_no_goal_never_a_traceback(instruction, rc, says, capsys):
    assert main(["augment", "take_pillbox", "--instruction", instruction]) == rc
    captured = capsys.readouterr()
    text = " ".join((captured.out + captured.err).split())
    assert says in text and "Traceback" not in text


@pytest.mark.parametrize(
    ("instruction", "says"),
    [("Bring me the red umbrella.", "'red umbrella'"), ("", "the instruction is empty")],
)
def test_run_with_an_impossible_instruction_alerts_at_once_saying_why(
    instruction, says, tmp_path, capsys
):
    trace = tmp_path / "t.jsonl"
    argv = ["run", "take_pillbox", "--instruction", instruction, "--trace", str(trace)]
    assert main(argv) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "ended by alert after 1 steps" in text and "not judged" in text
    from ialp.trace import read_trace

    step = next(r for r in read_trace(trace) if r["kind"] == "step")
    assert step["decision"]["action"] == "(alert)" and says in step["decision"]["reason"]
