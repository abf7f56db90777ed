from __future__ import annotations

import pytest

from ialp.cli import main


def test_tasks_lists_the_five(capsys):
    assert main(["tasks"]) == 0
    out = capsys.readouterr().out
    for name in ("place_box", "take_jacket", "take_pillbox", "insert_book", "lift_bucket"):
        assert name in out


@pytest.mark.parametrize(
    "task", ["place_box", "take_jacket", "take_pillbox", "insert_book", "lift_bucket"]
)
def test_plan_prints_a_valid_plan(task, capsys):
    assert main(["plan", task]) == 0
    out = capsys.readouterr().out
    assert "goal holds" in out and "not executable" not in out


def test_unknown_task_is_one_clear_line(capsys):
    assert main(["plan", "place_bx"]) == 2
    err = capsys.readouterr().err
    assert "did you mean 'place_box'" in err and "Traceback" not in err


def test_domain_check_accepts_the_room_domain_and_rejects_a_broken_one(tmp_path, capsys):
    from ialp.pddl import domain_text

    good = tmp_path / "room.pddl"
    good.write_text(domain_text())
    assert main(["domain", "--check", str(good)]) == 0
    bad = tmp_path / "bad.pddl"
    bad.write_text("(define (domain d) (:predicates (p ?x)) (:action a :parameters (?x)")
    assert main(["domain", "--check", str(bad)]) == 2
    assert "unclosed" in capsys.readouterr().err
    assert main(["domain", "--check", str(tmp_path / "missing.pddl")]) == 2


def test_no_command_prints_help(capsys):
    assert main([]) == 2
    assert "usage" in capsys.readouterr().out


def test_bench_ablation_resumes_and_merges_configurations(tmp_path, capsys):
    args = ["bench", "ablation", "--configs", "classical", "--tasks", "place_box"]
    args += ["--objects", "relevant"]
    assert main([*args, "--obs", "2", "--out", str(tmp_path)]) == 0
    log = tmp_path / "-" / "relevant" / "outcomes.jsonl"
    # the three baselines are always decided beside what was asked for
    assert len(log.read_text().splitlines()) == 3 * 2
    assert main([*args, "--obs", "3", "--out", str(tmp_path), "--resume"]) == 0
    out = capsys.readouterr().out
    assert "resuming: 6 decisions" in out
    assert "| classical (oracle) | all | relevant | 100% (44–100) n=3 |" in out
    assert "| heuristic (h_add, no LLM) | all |" in out
    assert len(log.read_text().splitlines()) == 3 * 3


def test_bench_ablation_resume_over_other_settings_says_what_differs(tmp_path, capsys):
    import json

    args = ["bench", "ablation", "--configs", "heuristic", "--tasks", "place_box"]
    args += ["--objects", "relevant", "--obs", "1", "--out", str(tmp_path)]
    assert main(args) == 0
    log = tmp_path / "-" / "relevant" / "outcomes.jsonl"
    recs = [json.loads(x) for x in log.read_text().splitlines()]
    log.write_text("".join(json.dumps({**r, "config_hash": "x"}) + "\n" for r in recs))
    capsys.readouterr()
    assert main([*args, "--resume"]) == 2
    err = capsys.readouterr().err
    assert "config_hash 'x' (this run:" in err and "Traceback" not in err
    assert len(log.read_text().splitlines()) == len(recs)  # nothing lost


def test_bench_ablation_unknown_configuration_is_one_clear_line(tmp_path, capsys):
    assert main(["bench", "ablation", "--configs", "ialp+exhaustve", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "ialp+exhaustive" in err and "Traceback" not in err


def test_unknown_goal_method_is_refused_by_the_parser(capsys):
    with pytest.raises(SystemExit) as e:
        main(["run", "place_box", "--goal", "pmi"])
    assert e.value.code == 2 and "score-pmi" in capsys.readouterr().err


def test_world_options_reach_the_world_and_bad_ones_are_one_clear_line(capsys):
    from ialp.cli import build_parser
    from ialp.cli_loop import make_world

    args = build_parser().parse_args(
        ["run", "place_box", "--world-option", "percept_noise=0.2", "--skill-failure", "0.3"]
    )
    world = make_world(args)
    assert world.config.percept_noise == 0.2 and world.config.skill_failure == 0.3
    assert make_world(build_parser().parse_args(["run", "place_box"])).config.skill_failure == 0
    assert main(["run", "place_box", "--world-option", "gravity=9.8"]) == 2
    err = capsys.readouterr().err
    assert "unknown option(s) gravity" in err and "skill_failure" in err
    assert "Traceback" not in err
    assert main(["run", "place_box", "--world-option", "gravity"]) == 2
    assert "expects KEY=VALUE" in capsys.readouterr().err


def test_bench_ablation_summarizes_an_outcomes_file(tmp_path, capsys):
    args = ["bench", "ablation", "--configs", "heuristic", "--tasks", "place_box"]
    assert main([*args, "--objects", "relevant", "--obs", "2", "--out", str(tmp_path)]) == 0
    log = tmp_path / "-" / "relevant" / "outcomes.jsonl"
    capsys.readouterr()
    assert main(["bench", "ablation", "--summarize", str(log)]) == 0
    assert "| heuristic (h_add, no LLM) | all | relevant | 100% (" in capsys.readouterr().out
    assert main(["bench", "ablation", "--summarize", str(tmp_path / "nope.jsonl")]) == 2
    assert "cannot read" in capsys.readouterr().err
