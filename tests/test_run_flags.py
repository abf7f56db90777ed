"""Every ``ialp run`` flag reaches the setting it names, and a flag that would change nothing
under the other settings is refused with a reason (``ialp.settings``)."""

from __future__ import annotations

import pytest

from ialp.cli import build_parser, main
from ialp.cli_loop import make_vlm, settings_from
from ialp.errors import ConfigError
from ialp.settings import resolve_run


def settings(*argv, environ=None):
    args = build_parser().parse_args(["run", "place_box", *argv])
    if environ is not None:
        from ialp import settings as mod

        return mod.resolve_run(
            {"planner": {"seed": 0}}, config_file=getattr(args, "config", None), environ=environ
        )
    return settings_from(args)


@pytest.mark.parametrize(
    ("argv", "check"),
    [
        ([], lambda s: s.planner.variant == "heuristic" and s.augment.goal == "read"),
        (["--planner", "llm"], lambda s: s.planner.selection == "exhaustive"),
        (["--paper"], lambda s: s.planner.variant == "ialp" and s.planner.k == 4),
        (["--paper"], lambda s: s.augment.goal == "generate"),  # the paper's goal by default
        (["--planner", "paper"], lambda s: s.augment.goal == "generate"),
        (["--paper", "--goal", "score"], lambda s: s.augment.goal == "score"),
        (["--variant", "uniform"], lambda s: s.planner.variant == "uniform"),
        (["--paper", "--k", "6"], lambda s: s.planner.k == 6),
        (["--paper", "--selection", "exhaustive"], lambda s: s.planner.selection == "exhaustive"),
        (["--paper", "--constrained"], lambda s: s.planner.constrained is True),
        (["--planner", "llm", "--examples", "0"], lambda s: s.planner.examples == 0),
        (["--planner", "llm", "--score", "logprob"], lambda s: s.planner.score == "logprob"),
        (["--faithful"], lambda s: s.augment.faithful and s.augment.goal == "generate"),
        (["--faithful"], lambda s: s.augment.checks == "llm" and s.augment.goal_not_done is False),
        (["--goal", "score"], lambda s: s.augment.goal == "score"),
        (["--max-failures", "4"], lambda s: s.agent.max_failures == 4),
        (["--no-avoid-cycles"], lambda s: s.agent.avoid_cycles is False),
        (["--max-steps", "9"], lambda s: s.agent.max_steps == 9),
        (["--seed", "7"], lambda s: s.planner.seed == 7 and s.augment.seed == 7),
        (["--world", "symbolic"], lambda s: s.world == "symbolic"),
        (["--world", "sim"], lambda s: s.world == "sim"),
        (
            ["--world", "sim", "--world-option", "noise=true"],
            lambda s: s.world == "sim" and s.world_options == {"noise": True},
        ),
        (["--skill-failure", "0.2"], lambda s: s.world_options == {"skill_failure": 0.2}),
        (["--percept-noise", "0.1"], lambda s: s.world_options == {"percept_noise": 0.1}),
        (
            ["--world-option", "skill_failure=0.3"],
            lambda s: s.world_options["skill_failure"] == 0.3,
        ),
    ],
)
def test_each_flag_reaches_its_setting(argv, check):
    assert check(settings(*argv))


@pytest.mark.parametrize(
    ("argv", "match"),
    [
        (["--k", "6"], "has no effect: the heuristic planner chooses without an LLM"),
        (["--examples", "2"], "has no effect: the heuristic planner"),
        (["--variant", "classical", "--score", "saycan"], "classical planner chooses without"),
        (["--planner", "llm", "--k", "6"], "has no effect with selection exhaustive"),
        (["--planner", "llm", "--constrained"], "has no effect with selection exhaustive"),
        (["--faithful", "--goal", "score"], "faithful runs the paper's prompts.*contradicts"),
        (["--paper", "--planner", "llm"], "contradict each other"),
        (["--max-failures", "0"], "must be >= 1"),
    ],
)
def test_flags_without_effect_are_errors_that_say_why(argv, match):
    with pytest.raises(ConfigError, match=match):
        settings(*argv)


def test_the_cli_reports_a_flag_without_effect_as_one_line(capsys):
    assert main(["run", "place_box", "--k", "6"]) == 2
    err = capsys.readouterr().err
    assert "no effect" in err and "Traceback" not in err


def test_vlm_flags():
    assert make_vlm(build_parser().parse_args(["run", "place_box"])) is None
    args = build_parser().parse_args(["run", "place_box", "--vlm-base-url", "http://x"])
    with pytest.raises(ConfigError, match="without --vlm"):
        make_vlm(args)
    args = build_parser().parse_args(["run", "place_box", "--vlm", "scripted:eyes"])
    vlm = make_vlm(args)
    assert vlm.name == "scripted" and vlm.model == "eyes"


def test_config_file_and_environment_in_that_order_below_flags(tmp_path):
    cfg = tmp_path / "run.toml"
    cfg.write_text(
        '[planner]\npreset = "paper"\nk = 5\n[augment]\ngoal = "score"\n'
        '[agent]\nmax_steps = 12\n[world]\nname = "symbolic"\noptions = { skill_failure = 0.2 }\n'
        "[llm]\nn_threads = 1\n"
    )
    env = {"IALP_PLANNER_K": "3", "IALP_AGENT_MAX_STEPS": "30", "IALP_AGENT_MAX_FAILURES": "5"}
    s = resolve_run({"planner": {"k": 7}}, config_file=cfg, environ=env)
    assert s.planner.k == 7 and s.sources["planner.k"] == "flags"  # flags win
    assert s.agent.max_steps == 12 and "config file" in s.sources["agent.max_steps"]
    assert s.agent.max_failures == 5 and s.sources["agent.max_failures"] == "environment"
    assert s.augment.goal == "score" and s.world_options == {"skill_failure": 0.2}
    s = resolve_run({}, config_file=None, environ={"IALP_PLANNER_PRESET": "paper"})
    assert s.planner.variant == "ialp"
    with pytest.raises(ConfigError, match=r"unknown planner setting 'kk'.*did you mean 'k'"):
        resolve_run({"planner": {"kk": 3}}, environ={})
    with pytest.raises(ConfigError, match="IALP_AGENT_MAX_STEP"):
        resolve_run({}, environ={"IALP_AGENT_MAX_STEP": "3"})
    bad = tmp_path / "bad.toml"
    bad.write_text("[plannr]\nk = 3\n")
    with pytest.raises(ConfigError, match=r"unknown section \[plannr\].*did you mean 'planner'"):
        resolve_run({}, config_file=bad, environ={})
    with pytest.raises(ConfigError, match="cannot use 'many'"):
        resolve_run({}, environ={"IALP_AGENT_MAX_STEPS": "many"})
