from __future__ import annotations

import json
from pathlib import Path

import pytest

from ialp.errors import IalpError
from ialp.view.episode import init_atoms, load_episode, problem_goal, resolve_trace

PROBLEM = """(define (problem current)
    (:domain room)
    (:objects
        paper_box - portable
        black_table wooden_table - surface
    )
    (:init
        (find black_table)
        (on   paper_box wooden_table)
    )
    (:goal (and (on paper_box black_table) (not (holding paper_box))))
)
"""


def test_init_and_goal_of_a_problem() -> None:
    assert init_atoms(PROBLEM) == ["(find black_table)", "(on paper_box wooden_table)"]
    assert problem_goal(PROBLEM) == "(and (on paper_box black_table) (not (holding paper_box)))"
    assert init_atoms("(define (problem p))") == []
    assert problem_goal("") == ""


def _steps(path: Path) -> list[dict]:
    recs = [json.loads(x) for x in path.read_text().splitlines()]
    return [r for r in recs if r["kind"] == "step"]


def test_every_step_with_its_candidates_and_the_chosen_one(llm_trace: Path) -> None:
    ep = load_episode(llm_trace)
    raw = _steps(llm_trace)
    assert len(ep["steps"]) == len(raw) == 7
    assert ep["header"]["task"] == "place_box"
    assert ep["result"]["success"] is True
    for s, r in zip(ep["steps"], raw, strict=True):
        assert s["action"] == r["decision"]["action"]
        assert [c["lp"] for c in s["candidates"]] == [
            c["logprob"] for c in r["decision"]["candidates"]
        ]
        assert sum(c["chosen"] for c in s["candidates"]) == (
            1 if any(c["action"] == s["action"] for c in r["decision"]["candidates"]) else 0
        )
        assert len(s["facts"]) == len(r["facts"])
        assert s["goal"] == "(on paper_box black_table)"


def test_state_change_is_the_difference_of_the_believed_states(llm_trace: Path) -> None:
    ep = load_episode(llm_trace)
    raw = _steps(llm_trace)
    for i in range(1, len(raw)):
        before = set(init_atoms(raw[i - 1]["problem"]))
        now = set(init_atoms(raw[i]["problem"]))
        assert set(ep["steps"][i]["added"]) == now - before
        assert set(ep["steps"][i]["removed"]) == before - now
    assert set(ep["steps"][0]["added"]) == set(init_atoms(raw[0]["problem"]))
    # the robot went to the paper box in step 1: step 2 believes it is there
    assert "(at paper_box)" in ep["steps"][1]["added"]


def test_frames_go_to_the_step_that_saw_them(sim_trace: Path) -> None:
    ep = load_episode(sim_trace)
    by_step = {s["n"]: s["frames"] for s in ep["steps"]}
    # step00-observe is what step 1 was chosen on; step02's scan was taken by step 2's action
    assert [f["what"] for f in by_step[1]] == ["observe"]
    assert [f["what"] for f in by_step[2]] == ["observe", "scan black table"]
    assert [f["what"] for f in by_step[3]] == ["observe"]
    assert ep["frames_found"] == 12
    assert all(f["rgb"].startswith("data:image/png;base64,") for f in by_step[1])
    assert {"rgb", "depth", "seg"} <= set(by_step[1][0])


def test_frames_can_be_linked_instead_of_inlined(sim_trace: Path) -> None:
    ep = load_episode(sim_trace, embed_frames=False)
    f = ep["steps"][0]["frames"][0]
    assert f["rgb"] == "pb-frames/000-step00-observe-rgb.png"
    assert (sim_trace.parent / f["rgb"]).is_file()


def test_not_a_trace_says_so(tmp_path: Path) -> None:
    p = tmp_path / "x.jsonl"
    p.write_text('{"kind": "something"}\n')
    with pytest.raises(IalpError, match="not an ialp trace"):
        load_episode(p)
    with pytest.raises(IalpError, match="no trace file"):
        load_episode(tmp_path / "missing.jsonl")
    with pytest.raises(IalpError, match="--frames: no folder"):
        load_episode(Path(__file__).parent / "data" / "place_box-llm.jsonl", frames=tmp_path / "n")


def test_an_interrupted_trace_has_no_result(tmp_path: Path, llm_trace: Path) -> None:
    lines = llm_trace.read_text().splitlines()
    p = tmp_path / "cut.jsonl"
    p.write_text("\n".join(lines[:3]) + "\n" + lines[3][:50])  # torn last line
    ep = load_episode(p)
    assert ep["result"] is None
    assert len(ep["steps"]) == 2


def test_a_row_finds_its_trace_when_the_run_is_read_from_elsewhere(tmp_path: Path) -> None:
    run = tmp_path / "somewhere" / "bench" / "m"
    (run / "traces" / "heuristic").mkdir(parents=True)
    t = run / "traces" / "heuristic" / "default-place_box-0.jsonl"
    t.write_text("{}\n")
    written = "runs/bench/m/traces/heuristic/default-place_box-0.jsonl"  # relative to another cwd
    assert resolve_trace(written, run) == t
    assert resolve_trace("", run) is None
    assert resolve_trace("runs/bench/m/traces/uniform/x.jsonl", run) is None


def test_large_evidence_is_summarised(tmp_path: Path, llm_trace: Path) -> None:
    recs = [json.loads(x) for x in llm_trace.read_text().splitlines()]
    step = next(r for r in recs if r["kind"] == "step")
    step["facts"][0]["evidence"] = {
        "mechanism": "grasp-sampler",
        "p": 0.5,
        "pixels": list(range(5000)),
        "note": "x" * 500,
        "nested": {"a": 1},
    }
    p = tmp_path / "t.jsonl"
    p.write_text("".join(json.dumps(r) + "\n" for r in recs))
    ev = load_episode(p)["steps"][0]["facts"][0][4]
    assert ev["mechanism"] == "grasp-sampler" and ev["p"] == 0.5
    assert ev["pixels"] == "(list of 5000)"
    assert ev["nested"] == "(dict of 1)"
    assert len(ev["note"]) == 120 and ev["note"].endswith("…")
