from __future__ import annotations

import json
import os

import pytest

from ialp.bench.ablation import OutcomeLog, run_ablation
from ialp.errors import IalpError
from ialp.llm.scripted import ScriptedBackend


def _alerting() -> ScriptedBackend:
    return ScriptedBackend(lambda prompt, n: ["(alert)"] * n)


def test_outcomes_stream_and_resume_skips_decided_sets(tmp_path):
    log = OutcomeLog(tmp_path / "outcomes.jsonl", model="m", seed=0, space="relevant")
    log.start([])
    be = _alerting()
    _, first = run_ablation(
        be,
        configs=["ialp"],
        tasks=["take_jacket"],
        n_obs=2,
        on_outcome=log.append,
        space="relevant",
    )
    lines = log.path.read_text().splitlines()
    assert len(lines) == 2 and json.loads(lines[0])["seed"] == 0

    done = log.load(3)
    assert [(o.config, o.index) for o in done] == [("ialp", 0), ("ialp", 1)]
    seen: list[int] = []
    rows, outcomes = run_ablation(
        _alerting(),
        configs=["ialp", "classical"],
        tasks=["take_jacket"],
        n_obs=3,
        space="relevant",
        done=done,
        on_outcome=lambda o: seen.append(o.index),
    )
    # only the new set of ialp (index 2) and the three classical ones were decided
    assert sorted(seen) == [0, 1, 2, 2]
    assert len(outcomes) == 6 and outcomes[:2] == first
    total = next(r for r in rows if r.config == "ialp" and r.task == "all")
    assert total.n == 3


def test_load_keeps_only_sets_inside_the_requested_count(tmp_path):
    log = OutcomeLog(tmp_path / "o.jsonl", model="m", seed=0, space="relevant")
    _, outcomes = run_ablation(
        None, configs=["classical"], tasks=["place_box"], n_obs=4, space="relevant"
    )
    log.start(outcomes)
    assert len(log.load(4)) == 4 and len(log.load(2)) == 2


@pytest.mark.parametrize(
    ("line", "match"),
    [
        ('{"config": "ialp"}', "not an ablation outcome"),
        ("not json", "not an ablation outcome"),
    ],
)
def test_load_rejects_foreign_lines(tmp_path, line, match):
    p = tmp_path / "o.jsonl"
    p.write_text(line + "\n")
    with pytest.raises(IalpError, match=match):
        OutcomeLog(p, model="m", seed=0, space="relevant").load(20)


def test_load_refuses_another_model_or_seed(tmp_path):
    p = tmp_path / "o.jsonl"
    _, outcomes = run_ablation(
        None, configs=["classical"], tasks=["place_box"], n_obs=1, space="relevant"
    )
    OutcomeLog(p, model="a", seed=0, space="relevant").start(outcomes)
    with pytest.raises(IalpError, match=r"model 'a' \(this run: 'b'\)"):
        OutcomeLog(p, model="b", seed=0, space="relevant").load(20)
    with pytest.raises(IalpError, match=r"seed 0 \(this run: 1\)"):
        OutcomeLog(p, model="a", seed=1, space="relevant").load(20)
    with pytest.raises(IalpError, match=r"space 'relevant' \(this run: 'all'\)"):
        OutcomeLog(p, model="a", seed=0, space="all").load(20)


def _rewrite(path, **changes):
    lines = [json.loads(x) for x in path.read_text().splitlines()]
    path.write_text("".join(json.dumps({**rec, **changes}) + "\n" for rec in lines))


def test_load_refuses_another_configuration_or_code_and_says_what_differs(tmp_path):
    p = tmp_path / "o.jsonl"
    _, outcomes = run_ablation(
        None, configs=["heuristic"], tasks=["place_box"], n_obs=2, space="relevant"
    )
    log = OutcomeLog(p, model="a", seed=0, space="relevant")
    log.start(outcomes)
    assert len(log.load(2)) == 2
    _rewrite(p, config_hash="0123456789abcdef")  # e.g. a changed K or a changed default
    with pytest.raises(IalpError, match="config_hash '0123456789abcdef'"):
        log.load(2)
    log.start(outcomes)
    _rewrite(p, code_hash="fedcba9876543210")
    with pytest.raises(IalpError, match="ialp's code changed"):
        log.load(2)


def test_config_hash_sees_every_field():
    from dataclasses import replace

    from ialp.bench.ablation import ABLATION_CONFIGS, config_hash

    base = ABLATION_CONFIGS["ialp"]
    assert config_hash(base, "all") == config_hash(replace(base), "all")
    assert config_hash(base, "all") != config_hash(replace(base, k=5), "all")
    assert config_hash(base, "all") != config_hash(base, "relevant")


def test_a_decision_appended_twice_counts_once(tmp_path):
    # two runs resumed on one folder at once append the same decisions twice
    from ialp.bench.ablation import read_outcomes

    log = OutcomeLog(tmp_path / "outcomes.jsonl", model="m", seed=0, space="relevant")
    log.start([])
    run_ablation(
        _alerting(), configs=["ialp"], tasks=["take_jacket"], n_obs=2,
        on_outcome=log.append, space="relevant",
    )  # fmt: skip
    lines = log.path.read_text().splitlines()
    log.path.write_text("\n".join([*lines, lines[1]]) + "\n")
    assert [(o.config, o.index) for o in log.load(5)] == [("ialp", 0), ("ialp", 1)]
    assert len(read_outcomes(log.path)) == 2


def test_a_second_run_on_the_same_folder_is_refused(tmp_path):
    fcntl = pytest.importorskip("fcntl")
    path = tmp_path / "outcomes.jsonl"
    lock = path.with_name("outcomes.jsonl.lock")
    with lock.open("w") as other:  # another process's run, holding the folder
        other.write("4242")
        other.flush()
        fcntl.flock(other, fcntl.LOCK_EX | fcntl.LOCK_NB)
        with pytest.raises(IalpError, match=r"another run \(process 4242\) is writing"):
            OutcomeLog(path, model="m", seed=0).start([])
        fcntl.flock(other, fcntl.LOCK_UN)
    log = OutcomeLog(path, model="m", seed=0)
    log.start([])  # free again: this process takes it, and may start it again
    log.start([])
    assert lock.read_text() == str(os.getpid())
