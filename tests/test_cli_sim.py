"""``ialp replay``, ``ialp run --world sim --save-frames`` and ``ialp bench sim``."""

from __future__ import annotations

import json

import pytest

from ialp.cli import main
from ialp.tasks import iter_tasks


@pytest.mark.integration
@pytest.mark.parametrize("task", [t.name for t in iter_tasks(None)])
def test_every_reference_plan_replays_in_the_simulated_room(task, tmp_path, capsys):
    rc = main(["replay", task, "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert rc == 0, out
    assert "goal reached; 0 failed step(s)" in out
    (png,) = tmp_path.glob("replay-*-map.png")
    assert png.stat().st_size > 10_000


def test_replay_plan_files(tmp_path, capsys):
    missing = tmp_path / "nope.txt"
    assert main(["replay", "place_box", "--plan", str(missing)]) == 2
    assert "--plan: no file" in capsys.readouterr().err
    empty = tmp_path / "empty.txt"
    empty.write_text("; nothing\n\n")
    assert main(["replay", "place_box", "--plan", str(empty)]) == 2
    assert "holds no action" in capsys.readouterr().err
    bad = tmp_path / "bad.txt"
    bad.write_text("(move paper_box)\n(fly paper_box)\n")
    assert main(["replay", "place_box", "--plan", str(bad)]) == 2
    assert f"{bad}:2" in capsys.readouterr().err
    short = tmp_path / "short.txt"
    short.write_text("(move paper_box) ; drive there\n(scan paper_box)\n(scan paper_box)\n")
    rc = main(
        [
            "replay",
            "place_box",
            "--plan",
            str(short),
            "--keep-going",
            "--save-frames",
            "--out",
            str(tmp_path),
        ]
    )
    out = capsys.readouterr().out
    assert rc == 1  # a step failed and the goal is not reached
    assert "already_seen" in out and "goal not reached" in out
    (frames,) = tmp_path.glob("replay-*-frames")
    kinds = {p.name.rsplit("-", 1)[1] for p in frames.iterdir()}
    assert kinds == {"rgb.png", "depth.png", "seg.png"}


def test_replay_refuses_an_unknown_world_option(capsys):
    assert main(["replay", "place_box", "--world-option", "nosie=true"]) == 2
    assert "unknown option(s) nosie" in capsys.readouterr().err


@pytest.mark.integration
def test_run_in_the_sim_saves_frames_and_the_map(tmp_path, capsys):
    trace = tmp_path / "t.jsonl"
    rc = main(["run", "place_box", "--world", "sim", "--save-frames", "--trace", str(trace)])
    out = capsys.readouterr().out
    assert rc == 0, out
    assert (tmp_path / "t-map.png").is_file()
    assert any((tmp_path / "t-frames").glob("*-rgb.png"))
    lines = [json.loads(x) for x in trace.read_text().splitlines()]
    steps = [r for r in lines if "outcome" in r]
    assert steps and all(s["observation"]["frames"][0]["rgb"] == [240, 320, 3] for s in steps)
    # every grounding predicate comes from the robot's own perception, none from the truth
    grounding = ("(at ", "(find ", "(detected ", "(graspable ", "(reachable ", "(placeable ")
    facts = [f for s in steps for f in s["facts"] if f["atom"].startswith(grounding)]
    assert facts and all(f["source"].startswith("perception:") for f in facts)
    assert {f["atom"].split()[0] for f in facts} == {g.strip() for g in grounding}


@pytest.mark.integration
def test_the_pill_box_in_the_shut_drawer_is_taken_on_what_the_robot_predicts(tmp_path, capsys):
    """The map has never seen the box (it lies in the shut drawer): ``at``/``find`` of it say
    ``observed: False``; after ``move drawer`` the robot keeps what its action predicts
    (``belief``, by the move) until the open drawer shows the box."""
    trace = tmp_path / "t.jsonl"
    rc = main(["run", "take_pillbox", "--world", "sim", "--trace", str(trace)])
    out = capsys.readouterr().out
    assert rc == 0 and "SUCCESS" in out, out
    steps = [r for r in map(json.loads, trace.read_text().splitlines()) if "outcome" in r]
    first = {f["atom"]: f for f in steps[0]["facts"]}
    assert first["(find pill_box)"]["value"] is False
    assert first["(find pill_box)"]["evidence"]["observed"] is False
    kept = [f for s in steps for f in s["facts"] if f["atom"] == "(at pill_box)"]
    predicted = [f for f in kept if f["source"] == "belief"]
    assert predicted and predicted[0]["evidence"]["predicted_by"] == "(move drawer)"
    assert kept[-1]["source"].startswith("perception:")  # seen at last


@pytest.mark.integration
def test_bench_sim_prints_its_figures(tmp_path, capsys):
    assert main(["bench", "sim", "--no-episodes", "--seeds", "1", "--out", str(tmp_path)]) == 0
    rows = json.loads((tmp_path / "sim.json").read_text())
    names = " ".join(r["figure"] for r in rows)
    assert "scene build" in names and "head frame 320x240" in names and "skill step" in names
    assert "noise on, oracle replanning: all tasks" in names
    assert all(r["value"] >= 0 for r in rows)


@pytest.mark.integration
def test_replay_with_noise_and_oracle_replanning(tmp_path, capsys):
    rc = main(
        [
            "replay",
            "take_jacket",
            "--replan",
            "--world-option",
            "noise=true",
            "--world-option",
            "slip=1.0",
            "--out",
            str(tmp_path),
        ]
    )
    out = capsys.readouterr().out
    assert "the oracle plans from the world's true state" in out
    assert "grasp_slipped" in out  # every grasp slips: it never gets there
    assert rc == 1 and "goal not reached" in out
