from __future__ import annotations

import pytest

from ialp.llm.types import Usage
from ialp.observation import SkillResult
from ialp.pddl import parse_action
from ialp.pddl.model import GroundAction
from ialp.planner.decision import Candidate, Decision
from ialp.tasks import get_task
from ialp.view.console import LEGEND, candidate_label, step_lines

TASK = get_task("take_pillbox")


def _act(text: str) -> GroundAction:
    return parse_action(text, TASK.domain, TASK.objects)


def _cand(text: str, lp: float, verdict: str = "ok", origin: str = "sample", **kw) -> Candidate:
    action = _act(text) if verdict != "unparseable" else None
    return Candidate(text, action, lp, 5, origin, 0, verdict, score=lp, **kw)


def _decision(chosen: str, cands: list[Candidate], calls: int = 3) -> Decision:
    return Decision(_act(chosen), "highest token probability", tuple(cands), 1, "", Usage(calls))


LONG = [
    _cand("(place pill_box white_table)", -0.4),
    _cand("(move pill_box)", -1.2, "infeasible", reason="(at drawer) does not hold"),
    _cand("(grasp pill_box)", -2.5, "infeasible"),
    _cand("I think the robot should now go and open the top drawer please", -3.0, "unparseable"),
    _cand("(move white_table)", -0.9),
]


@pytest.mark.parametrize("width", [80, 60, 120])
def test_a_step_fits_two_lines_of_the_width(width: int) -> None:
    d = _decision("(place pill_box white_table)", LONG)
    ok = SkillResult(_act("(place pill_box white_table)"), True)
    lines = step_lines(12, d, ok, width=width)
    assert len(lines) == 2
    assert all(len(x) <= width for x in lines)
    assert lines[0].startswith(" 12 (place pill_box white_table)  ok")
    assert lines[0].endswith("3 calls 0.0s")
    # the chosen candidate first, then the best that passed; refusals are counted
    assert lines[1].lstrip().startswith("(place pill_box white_table) -0.4")
    if width >= 80:
        assert "(move white_table) -0.9" in lines[1]
        assert "(+2; 3 refused)" in lines[1]


def test_a_failed_step_names_its_failure() -> None:
    d = _decision("(move white_table)", LONG)
    bad = SkillResult(_act("(move white_table)"), False, "blocked", ("white_table",))
    line1, _ = step_lines(3, d, bad)
    assert "FAILED blocked" in line1


def test_labels_show_scores_and_verdicts() -> None:
    assert candidate_label(LONG[1]) == "(move pill_box) -1.2 infeasible"
    assert candidate_label(LONG[3]).startswith("I think the robot should")
    null = Candidate(
        "(move door)", _act("(move door)"), 0.0, 0, "null", 0, "ok", components={"h": 4.0}
    )
    assert candidate_label(null) == "(move door) h=4"


def test_the_legend_fits_80_columns() -> None:
    assert len(LEGEND) <= 80
