from __future__ import annotations

import pytest

from ialp.errors import ConfigError, UnknownNameError
from ialp.pddl import Atom, GroundAction
from ialp.tasks import get_task
from ialp.world import WORLDS, Observation, SymbolicWorld, SymbolicWorldConfig, World


def test_symbolic_world_is_a_world_and_registered():
    w = WORLDS.make("symbolic")
    assert isinstance(w, World)
    with pytest.raises(UnknownNameError, match="did you mean 'symbolic'"):
        WORLDS.make("symbolik")


def test_reference_plan_runs_and_reaches_the_goal():
    t = get_task("take_pillbox")
    w = SymbolicWorld()
    obs = w.reset(t, seed=1)
    assert isinstance(obs, Observation) and obs.step == 0
    for a in t.reference_plan:
        r = w.execute(a)
        assert r.ok, r.reason
    from ialp.pddl import holds

    assert holds(t.goal, w.true_state().atoms)
    assert r.ends_episode and w.observe().visited == ("drawer", "user")


def test_percepts_report_grounding_and_sensors_never_on_in():
    t = get_task("place_box")
    obs = SymbolicWorld().reset(t)
    preds = {p.predicate for p in obs.percepts}
    assert preds == {
        "at",
        "find",
        "detected",
        "graspable",
        "reachable",
        "placeable",
        "holding",
        "opened",
    }
    p = obs.percept("find", ("paper_box",))
    assert p.value is True and p.mechanism == "voxel-map+a*"
    assert obs.percept("on", ("paper_box", "wooden_table")) is None


def test_infeasible_skill_is_refused_with_reason_and_changes_nothing():
    t = get_task("place_box")
    w = SymbolicWorld()
    w.reset(t)
    before = w.true_state()
    r = w.execute(GroundAction("grasp", ("paper_box",)))
    assert not r.ok and "(at paper_box) is false" in r.reason
    assert w.true_state() == before


def test_failures_and_noise_are_seeded():
    t = get_task("place_box")
    cfg = SymbolicWorldConfig(skill_failure=0.5, percept_noise=0.3)

    def run(seed):
        w = SymbolicWorld(cfg)
        w.reset(t, seed=seed)
        flips = [p.evidence.get("noise") for p in w.observe().percepts]
        oks = [w.execute(GroundAction("move", ("paper_box",))).ok for _ in range(6)]
        return flips, oks

    assert run(3) == run(3)
    flips, oks = run(3)
    assert "flipped" in flips and False in oks
    assert run(3) != run(4)


def test_config_is_validated():
    with pytest.raises(ConfigError, match="probability"):
        SymbolicWorldConfig(skill_failure=1.5)
    with pytest.raises(ConfigError, match="accepted"):
        SymbolicWorldConfig(noisy_predicates=("on",))
    with pytest.raises(ConfigError, match="reset"):
        SymbolicWorld().observe()


def test_atoms_are_values():
    assert Atom("at", ("x",)) == Atom("at", ("x",))
