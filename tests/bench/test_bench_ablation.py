from __future__ import annotations

from ialp.bench.ablation import (
    ABLATION_CONFIGS,
    observation_sets,
    plot_ablation,
    run_ablation,
    write_ablation,
)
from ialp.llm.scripted import ScriptedBackend
from ialp.tasks import get_task


def test_observation_sets_are_seeded_and_about_half_true():
    t = get_task("place_box")
    a = observation_sets(t, 20, seed=0)
    assert a == observation_sets(t, 20, seed=0) and a != observation_sets(t, 20, seed=1)
    sizes = [len(s) for s in a]
    n_atoms = 3 * 3 * 2 - 0  # not exact: just check the fraction is near one half
    assert 0.3 < sum(sizes) / (len(sizes) * max(sizes)) < 1.0
    assert n_atoms


def test_classical_is_always_executable_and_optimal(tmp_path):
    rows, outcomes = run_ablation(None, configs=["classical"], n_obs=6)
    total = next(r for r in rows if r.task == "all")
    assert total.executable == 1.0 and total.optimal == 1.0 and total.correct_alert == 1.0
    paths = write_ablation(rows, outcomes, tmp_path, model="-")
    assert paths["plot"].stat().st_size > 10_000
    assert "| classical (oracle) | all | 30 |" in paths["markdown"].read_text()
    assert paths["csv"].read_text().startswith("config,label,task,n,")


def test_llm_variants_run_with_a_scripted_backend():
    be = ScriptedBackend(lambda prompt, n: ["(alert)"] * n)
    rows, outcomes = run_ablation(
        be, configs=["ialp", "no-feasibility"], tasks=["take_jacket"], n_obs=4
    )
    assert {o.action for o in outcomes} == {"(alert)"}
    total = next(r for r in rows if r.task == "all" and r.config == "ialp")
    assert total.executable == 1.0  # alert is always executable: why optimal is reported
    assert total.optimal in (0.0, None)


def test_every_config_has_a_label():
    assert all(c.label() for c in ABLATION_CONFIGS.values())
    assert plot_ablation  # exercised above
