from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from ialp.errors import IalpError
from ialp.view.report import EpisodeRecord, _ablation_groups, failure_category, make_report

DATA = Path(__file__).parent / "data"


def _outcome(config: str, task: str, index: int, optimal: bool, **kw: object) -> dict:
    return {
        "config": config, "task": task, "index": index, "action": "(stop)",
        "executable": True, "solvable": True, "optimal": optimal, "alert": False,
        "llm_calls": 0, "seconds": 0.01, "rounds": 1, "goal_holds": False,
        "space": "instruction", "model": "llama-cpp:smollm2-135m", **kw,
    }  # fmt: skip


def _write(path: Path, recs: list[dict]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("".join(json.dumps(r) + "\n" for r in recs))


@pytest.fixture
def run(tmp_path: Path) -> Path:
    root = tmp_path / "bench"
    first = [
        _outcome(c, t, i, optimal=(c == "heuristic" or i == 0))
        for c in ("uniform", "heuristic")
        for t in ("place_box", "lift_bucket")
        for i in range(3)
    ]
    _write(root / "ablation" / "m" / "instruction" / "outcomes.jsonl", first)
    # a re-check of the same decisions: not counted twice, the first file wins
    _write(
        root / "recheck" / "m" / "instruction" / "outcomes.jsonl",
        [_outcome("uniform", "place_box", 0, optimal=False)],
    )
    ep = root / "episodes" / "m"
    ep.mkdir(parents=True)
    shutil.copy(DATA / "place_box-llm.jsonl", ep / "llm-place_box-0.jsonl")
    rows = []
    for planner, ok in (("heuristic", True), ("heuristic", False), ("uniform", False)):
        rows.append(
            {"task": "place_box", "success": ok, "goal_reached": ok,
             "ended_by": "stop" if ok or planner == "heuristic" else "step-limit",
             "steps": 9, "llm_calls": 5, "planning_s": 4.0,
             "durations": {"navigation": 24.0, "perception": 6.0, "manipulation": 45.0},
             "failed_skills": 0, "trace": "", "mode": "default" if planner == "heuristic"
             else "baseline", "planner": planner, "model": "llama-cpp:smollm2-135m"}
        )  # fmt: skip
    _write(ep / "episodes.jsonl", rows)
    goals = [
        {"method": m, "split": split, "correct": ok, "model": "llama-cpp:smollm2-135m"}
        for m, split, ok in (
            ("score", "dev", True), ("score", "dev", False), ("score", "held-out", False),
            ("generate", "dev", False), ("generate", "held-out", True),
        )
    ]  # fmt: skip
    _write(root / "goals" / "m" / "goals.jsonl", goals)
    return root


def test_the_report_draws_every_figure_and_writes_the_page(run: Path, tmp_path: Path) -> None:
    rep = make_report(run, tmp_path / "out")
    names = sorted(p.name for p in rep.files)
    for stem in (
        "ablation-smollm2-135m-instruction",
        "episodes-episodes_m",
        "time-episodes_m",
        "token-probs-episodes_m",
        "failures",
        "goals-smollm2-135m",
    ):
        assert f"{stem}.png" in names and f"{stem}.svg" in names, stem
        assert (tmp_path / "out" / f"{stem}.png").stat().st_size > 5000
    md = (tmp_path / "out" / "report.md").read_text()
    for p in rep.files:
        if p.suffix == ".png":
            assert f"]({p.name})" in md
    # the time table of the default planner: 24 s navigation, 45 + 6 s manipulation, 4 s planning
    assert "| Navigation | 24 |" in md and "| Manipulation | 51 |" in md
    assert "| Planning | 4 |" in md
    assert "first category whose rule applies" in md
    assert "| score | 1/2 (50%) | 0/1 (0%) | 1/3 (33%) |" in md
    assert "| generate | 0/1 (0%) | 1/1 (100%) | 1/2 (50%) |" in md


def test_ablation_keeps_the_first_file_of_a_decision(run: Path) -> None:
    groups = _ablation_groups(run)
    (key,) = groups
    assert key == ("llama-cpp:smollm2-135m", "instruction")
    outcomes = groups[key]
    assert len(outcomes) == 12
    first = next(o for o in outcomes if (o.config, o.task, o.index) == ("uniform", "place_box", 0))
    assert first.optimal is True


def _rec(**kw: object) -> EpisodeRecord:
    base: dict = {
        "task": "place_box", "success": False, "goal_reached": False, "ended_by": "alert",
        "steps": 5, "planning_s": 1.0, "durations": {}, "failed_skills": 0, "planner": "p",
        "model": "m", "mode": "default", "source": "x/episodes.jsonl",
    }  # fmt: skip
    base.update(kw)
    return EpisodeRecord(**base)


def test_failure_rule() -> None:
    assert failure_category(_rec(success=True)) is None
    # the goal read from the instruction is not the gold goal
    assert failure_category(_rec(goal="(on paper_box wooden_table)")) == "promptable predicates"
    # without a trace: stopped while the gold goal does not hold
    assert failure_category(_rec(ended_by="stop")) == "promptable predicates"
    right = "(on paper_box black_table)"
    assert failure_category(_rec(goal=right, refused=["(detected paper_box) is false"])) == (
        "grounding"
    )
    assert failure_category(_rec(goal=right, flipped=2)) == "grounding"
    assert failure_category(_rec(goal=right, refused=["(holding paper_box) is false"])) == (
        "promptable predicates"
    )
    assert failure_category(_rec(goal=right, failed_skills=3)) == "skill"
    assert failure_category(_rec(goal=right, failed_skills=3, ended_by="stop")) == "planning"
    assert failure_category(_rec(goal=right)) == "planning"
    gold_and = "(and (holding blue_jacket) (at door))"
    assert failure_category(_rec(task="take_jacket", goal=gold_and)) == "planning"
    swapped = "(and (at door) (holding blue_jacket))"
    assert failure_category(_rec(task="take_jacket", goal=swapped)) == "planning"


def test_an_empty_folder_says_what_it_looks_for(tmp_path: Path) -> None:
    with pytest.raises(IalpError, match=r"no outcomes\.jsonl"):
        make_report(tmp_path)
    with pytest.raises(IalpError, match="no run folder"):
        make_report(tmp_path / "missing")
