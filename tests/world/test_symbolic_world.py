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


def test_infeasible_skill_is_refused_with_what_the_skill_senses_and_changes_nothing():
    t = get_task("place_box")
    w = SymbolicWorld()
    w.reset(t)
    before = w.true_state()
    r = w.execute(GroundAction("grasp", ("paper_box",)))
    assert not r.ok and r.failure == "too_far" and r.about == ("paper_box",)
    assert r.reason == "too_far: the robot is not at paper box"
    assert "(" not in r.reason  # no precondition text, no atom of the true state
    # the real cause is kept for the trace only
    assert w.privileged()["refused"].startswith("(at paper_box) is false")
    assert w.privileged()["injected"] is False
    assert w.true_state() == before


def test_scan_of_something_in_a_closed_drawer_says_not_seen_and_not_where_it_is():
    t = get_task("take_pillbox")
    w = SymbolicWorld()
    w.reset(t)
    assert w.execute(GroundAction("move", ("pill_box",))).ok is False  # no path: not found
    w.execute(GroundAction("move", ("drawer",)))
    r = w.execute(GroundAction("scan", ("pill_box",)))
    assert not r.ok and r.failure in ("not_seen", "too_far")
    assert "drawer" not in r.reason


def test_injected_failures_look_like_real_ones():
    t = get_task("place_box")
    w = SymbolicWorld(SymbolicWorldConfig(skill_failure=1.0))
    w.reset(t)
    r = w.execute(GroundAction("move", ("paper_box",)))
    assert not r.ok and r.failure == "blocked" and "inject" not in r.reason
    assert w.privileged() == {"flipped_percepts": [], "injected": True, "p": 1.0}
    assert set(r.to_dict()) == {
        "action", "ok", "failure", "about", "reason", "durations", "modelled", "ends_episode"
    }  # fmt: skip


def test_failures_and_noise_are_seeded():
    t = get_task("place_box")
    cfg = SymbolicWorldConfig(skill_failure=0.5, percept_noise=0.3)

    def run(seed):
        w = SymbolicWorld(cfg)
        w.reset(t, seed=seed)
        obs = w.observe()
        flips = w.privileged()["flipped_percepts"]
        assert all("noise" not in p.evidence for p in obs.percepts)  # the robot cannot know
        oks = [w.execute(GroundAction("move", ("paper_box",))).ok for _ in range(6)]
        return flips, oks

    assert run(3) == run(3)
    flips, oks = run(3)
    assert flips and False in oks
    assert run(3) != run(4)


def test_skill_results_refuse_free_text_and_foreign_objects():
    from ialp.world import SkillResult

    a = GroundAction("grasp", ("book",))
    with pytest.raises(UnknownNameError, match="not_seen"):
        SkillResult(a, False, "the book is in the drawer")
    with pytest.raises(ConfigError, match="needs a failure code"):
        SkillResult(a, False)
    with pytest.raises(ConfigError, match="only name the action's arguments"):
        SkillResult(a, False, "not_seen", ("drawer",))


def test_config_is_validated():
    with pytest.raises(ConfigError, match="probability"):
        SymbolicWorldConfig(skill_failure=1.5)
    with pytest.raises(ConfigError, match=r"not a perceived predicate.*accepted: at, find"):
        SymbolicWorld(SymbolicWorldConfig(noisy_predicates=("on",))).reset(get_task("place_box"))
    with pytest.raises(ConfigError, match="reset"):
        SymbolicWorld().observe()


def test_atoms_are_values():
    assert Atom("at", ("x",)) == Atom("at", ("x",))


def test_every_registered_world_passes_the_contract_check():
    from ialp.world.check import check_world

    for spec in WORLDS:
        for task in ("place_box", "take_pillbox"):
            check_world(WORLDS.make(spec.name), get_task(task))


def test_the_contract_check_names_what_a_broken_world_does_wrong():
    from ialp.world.check import WorldCheckError, check_world

    class Raises(SymbolicWorld):
        def execute(self, action):
            if action.name != "stop":
                raise RuntimeError("gripper jammed")
            return super().execute(action)

    with pytest.raises(WorldCheckError, match="raised RuntimeError: gripper jammed"):
        check_world(Raises(), get_task("place_box"))

    class IgnoresTheSeed(SymbolicWorld):
        resets = 0

        def reset(self, task, *, seed=None, scene=None, options=None):
            IgnoresTheSeed.resets += 1
            return super().reset(task, seed=IgnoresTheSeed.resets)

    with pytest.raises(WorldCheckError, match="same seed gave different observations"):
        check_world(IgnoresTheSeed(SymbolicWorldConfig(percept_noise=0.5)), get_task("place_box"))
    with pytest.raises(WorldCheckError, match="is not a World"):
        check_world(object(), get_task("place_box"))


def test_world_options_and_scenes_are_checked():
    t = get_task("place_box")
    w = WORLDS.make("symbolic", skill_failure=0.2)
    assert w.config.skill_failure == 0.2
    w.reset(t, options={"skill_failure": 1.0})
    assert w.config.skill_failure == 1.0
    assert not w.execute(GroundAction("move", ("paper_box",))).ok
    w.reset(t)  # options last one episode
    assert w.config.skill_failure == 0.2
    with pytest.raises(ConfigError, match=r"unknown option.*accepted: skill_failure"):
        w.reset(t, options={"skil_failure": 0.1})
    with pytest.raises(ConfigError, match=r"unknown option.*accepted: skill_failure"):
        WORLDS.make("symbolic", friction=0.3)
    with pytest.raises(ConfigError, match="no scenes"):
        w.reset(t, scene="kitchen")
    with pytest.raises(ConfigError, match="probability"):
        w.reset(t, options={"percept_noise": 2.0})
