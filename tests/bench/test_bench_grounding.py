"""``ialp bench grounding``: map perception scored against the simulator's truth."""

from __future__ import annotations

import json

import pytest

from ialp.bench.grounding import Counts, run_grounding
from ialp.cli import main
from ialp.errors import ConfigError


def test_counts():
    c = Counts()
    for pred, truth in ((True, True), (True, False), (False, True), (False, False)):
        c.add(pred, truth)
    assert (c.tp, c.fp, c.fn, c.tn, c.n) == (1, 1, 1, 1, 4)
    assert c.precision == 0.5 and c.recall == 0.5
    assert Counts().precision == 1.0  # nothing predicted, nothing wrong


def test_clean_recognition_is_exact_on_a_small_run(tmp_path):
    rep = run_grounding(scenes=("room",), seeds=1, poses=2, lookup="words", pictures=tmp_path)
    for p in ("find", "at", "detected"):
        c = rep.counts[p]
        assert c.n == 2 * 14
        assert c.precision == 1.0 and c.recall == 1.0, (p, rep.errors)
    assert len(rep.step_seconds) == 2
    names = {p.name for p in (tmp_path / "room-miss 0_confusion 0").iterdir()}
    assert names == {"occupancy-astar.png", "frame-mask.png", "voxels-by-instance.png"}


def test_unknown_predicates_are_refused():
    with pytest.raises(ConfigError, match=r"unknown predicate.*graspabel.*accepted: find, at"):
        run_grounding(predicates=("graspabel",))


@pytest.mark.integration
def test_the_command_writes_its_tables(tmp_path, capsys):
    rc = main(
        [
            "bench",
            "grounding",
            "--scenes",
            "studio",
            "--seeds",
            "1",
            "--poses",
            "2",
            "--first-seed",
            "100",
            "--out",
            str(tmp_path),
        ]
    )
    assert rc == 0
    rows = json.loads((tmp_path / "grounding.json").read_text())
    assert {r["condition"] for r in rows} == {"miss 0, confusion 0", "miss 0.1, confusion 0.05"}
    out = capsys.readouterr().out
    assert "ms per step" in out and "seeds 100–100" in out
    errors = [json.loads(x) for x in (tmp_path / "grounding-errors.jsonl").read_text().splitlines()]
    assert all(e["seed"] == 100 for e in errors)  # the held-out seeds really are used


def test_manipulation_predicates_are_judged_by_what_the_simulator_does(tmp_path):
    rep = run_grounding(
        predicates=("graspable", "reachable", "placeable"),
        scenes=("room",),
        seeds=1,
        poses=1,
        lookup="words",
        pictures=tmp_path,
    )
    assert set(rep.counts) == {
        "graspable",
        "reachable",
        "placeable",
        "reachable from the move pose",
    }
    assert rep.counts["graspable"].n > 0 and rep.counts["placeable"].n > 0
    assert len(rep.step_seconds) == 1
    assert {"chosen_grasp_tried", "unobserved_prior", "far_unobserved_left_out"} <= set(rep.extra)
    for e in rep.errors:  # every disagreement carries its evidence
        assert e["atom"].startswith("(") and "evidence" in e
    folder = next((tmp_path / "manipulation").iterdir())
    assert {p.name for p in folder.iterdir()} >= {"reachability.png", "surface.png"}


def test_map_and_manipulation_predicates_are_run_apart():
    with pytest.raises(ConfigError, match="separately"):
        run_grounding(predicates=("find", "graspable"))


def test_the_reachability_map_is_timed():
    from ialp.bench.grounding import measure_reach_map

    r = measure_reach_map(samples=20_000)
    assert r["samples"] == 20_000 and r["cells"] > 0
    assert r["build_s"] > 0 and r["lookups_per_s"] > 0 and r["lookups6_per_s"] > 0
    assert 0.0 < r["hit_rate_of_new_samples"] < 1.0
