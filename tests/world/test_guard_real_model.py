"""The guard with the embedded model: the default preset reads only observations."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "augment"))
from augment_fixtures import minilm, smollm2  # noqa: F401  (fixtures)

from ialp.augment.augmenter import AugmentConfig
from ialp.planner import planner_config
from ialp.planner.agent import IALPPlanner
from ialp.tasks import get_task
from ialp.world import SymbolicWorld, SymbolicWorldConfig
from ialp.world.guard import audit_planning


@pytest.mark.integration
def test_default_preset_with_the_embedded_model_reads_only_observations(smollm2, minilm):  # noqa: F811
    task = get_task("take_pillbox")

    def fresh():
        smollm2.clear_cache()  # both runs start from the same backend state
        return smollm2

    def make_planner(backend):
        return IALPPlanner(
            backend, task.domain, planner_config("default"), AugmentConfig(),
            matcher=minilm, task_name=task.name,
        )  # fmt: skip

    report = audit_planning(
        lambda: SymbolicWorld(SymbolicWorldConfig(0.3, 0.0)),
        make_planner,
        task,
        make_backend=fresh,
        max_steps=4,
        seed=1,
    )
    assert report.ok, report.problems
    assert report.steps >= 2 and report.prompts >= 1  # the default reads the goal without one
