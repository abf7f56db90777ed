from __future__ import annotations

import json

import pytest

from ialp.bench.ablation import OutcomeLog, run_ablation
from ialp.errors import IalpError
from ialp.llm.scripted import ScriptedBackend


def _alerting() -> ScriptedBackend:
    return ScriptedBackend(lambda prompt, n: ["(alert)"] * n)


def test_outcomes_stream_and_resume_skips_decided_sets(tmp_path):
    log = OutcomeLog(tmp_path / "outcomes.jsonl", model="m", seed=0)
    log.start([])
    be = _alerting()
    _, first = run_ablation(
        be, configs=["ialp"], tasks=["take_jacket"], n_obs=2, on_outcome=log.append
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
        done=done,
        on_outcome=lambda o: seen.append(o.index),
    )
    # only the new set of ialp (index 2) and the three classical ones were decided
    assert sorted(seen) == [0, 1, 2, 2]
    assert len(outcomes) == 6 and outcomes[:2] == first
    total = next(r for r in rows if r.config == "ialp" and r.task == "all")
    assert total.n == 3


def test_load_keeps_only_sets_inside_the_requested_count(tmp_path):
    log = OutcomeLog(tmp_path / "o.jsonl", model="m", seed=0)
    _, outcomes = run_ablation(None, configs=["classical"], tasks=["place_box"], n_obs=4)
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
        OutcomeLog(p, model="m", seed=0).load(20)


def test_load_refuses_another_model_or_seed(tmp_path):
    p = tmp_path / "o.jsonl"
    _, outcomes = run_ablation(None, configs=["classical"], tasks=["place_box"], n_obs=1)
    OutcomeLog(p, model="a", seed=0).start(outcomes)
    with pytest.raises(IalpError, match="model 'a' and seed 0"):
        OutcomeLog(p, model="b", seed=0).load(20)
    with pytest.raises(IalpError, match="seed 1"):
        OutcomeLog(p, model="a", seed=1).load(20)
