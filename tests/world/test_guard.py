"""The planner's side sees only what a robot could sense: a guard for every world and preset.

The LLM here is the scripted test double (the guard is about what flows where, not about how
well a model plans); ``tests/world/test_guard_real_model.py`` runs the default preset with the
embedded model.
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from ialp.augment.augmenter import AugmentConfig
from ialp.llm.scripted import ScriptedBackend
from ialp.planner import PRESETS, planner_config
from ialp.planner.agent import IALPPlanner
from ialp.tasks import get_task
from ialp.world import WORLDS, SkillResult, SymbolicWorld, SymbolicWorldConfig
from ialp.world.guard import audit_planning, observation_problems

TASK = get_task("take_pillbox")
EXTRACTION = (
    '{"object_name": "pill_box", "related_object_name": "drawer", "other_object_names": ["user"]}'
)


def _replies(prompt, n):
    last = prompt[-1].content if not isinstance(prompt, str) else prompt
    if last.startswith("The instruction:"):
        return [EXTRACTION] * n
    if "goal" in last.lower() and "next action" not in last.lower():
        return ["(and (holding pill_box) (at user))"] * n
    return ["(move drawer)", "(scan drawer)", "(pull drawer)", "(move user)"][:n]


def _backend():
    return ScriptedBackend(_replies)


#: Every preset, the null variants and the paper's faithful mode.
PLANNERS = {
    **{name: (planner_config(name), {}) for name in PRESETS},
    "uniform": (planner_config("default", variant="uniform"), {}),
    "heuristic": (planner_config("default", variant="heuristic"), {}),
    "classical": (planner_config("default", variant="classical"), {}),
    "faithful": (planner_config("paper"), {"faithful": True}),
}


def _planner_factory(name, seed=0):
    cfg, augment = PLANNERS[name]
    cfg = replace(cfg, seed=seed)  # the uniform null's draws

    def make(backend):
        return IALPPlanner(
            backend,
            TASK.domain,
            cfg,
            AugmentConfig(matcher="lexical", **augment),
            task_name=TASK.name,
        )

    return make


def _world_factories():
    """Every registered world, in the settings where a leak would show: skill failures
    injected (and, for the symbolic world, a second entry with percepts flipped too)."""
    out = {}
    for name in WORLDS.names():
        if name == "symbolic":  # seed 1: the first move fails, so refusals are audited
            out[name] = lambda: SymbolicWorld(SymbolicWorldConfig(0.3, 0.0))
            out["symbolic+noise"] = lambda: SymbolicWorld(SymbolicWorldConfig(0.3, 0.05))
        elif name == "sim":  # slips and localisation errors drawn, as a leak would show them
            out[name] = lambda: WORLDS.make("sim", noise=True, slip=0.3)
        else:  # pragma: no cover - worlds added later are audited the same way
            out[name] = lambda name=name: WORLDS.make(name)
    return out


@pytest.mark.parametrize("world", sorted(_world_factories()))
@pytest.mark.parametrize("planner", sorted(PLANNERS))
def test_planning_reads_only_observations(world, planner):
    # every audited episode must hold the guard; a planner that may stop or alert at once
    # (the uniform null) gets up to three seeds to reach a second step
    for seed in (1, 2, 3):
        report = audit_planning(
            _world_factories()[world],
            _planner_factory(planner, seed),
            TASK,
            make_backend=_backend,
            max_steps=8,
            seed=seed,
        )
        assert report.ok, report.problems
        if report.steps >= 2:
            break
    assert report.steps >= 2 and report.prompts >= 1  # the default reads the goal without one


class _LeakyWorld(SymbolicWorld):
    """The old symbolic world: a refusal explains itself with the true state."""

    def execute(self, action):
        result = super().execute(action)
        if result.ok:
            return result
        why = self.privileged().get("refused", "")

        class Leaky(SkillResult):
            @property
            def reason(self):  # type: ignore[override]
                return f"skill refused: {why}"

        return Leaky(result.action, False, result.failure, result.about, result.durations)


class _Stubborn:
    """A planner that tries to scan the pill box inside the closed drawer, then alerts."""

    def __init__(self, backend):
        self.inner = IALPPlanner(
            None, TASK.domain, planner_config("default", variant="heuristic"),
            AugmentConfig(matcher="lexical", goal="generate"),
        )  # fmt: skip
        self.n = 0

    def reset(self, instruction, obs):
        pass

    def get_action(self, obs):
        from ialp.pddl.model import GroundAction
        from ialp.planner import Decision

        self.n += 1
        names = ["(move drawer)", "(scan pill_box)", "(alert)"]
        name = names[min(self.n - 1, 2)]
        action = GroundAction(name.strip("()").split()[0], tuple(name.strip("()").split()[1:]))
        return Decision(action, "scripted", (), 1, "")

    def update(self, result):
        pass


def test_the_guard_fails_when_a_refusal_carries_an_atom_of_the_true_state():
    leaky = audit_planning(_LeakyWorld, _Stubborn, TASK, max_steps=3)
    assert not leaky.ok
    text = " ".join(leaky.problems)
    assert "names (in pill_box drawer) of the true state" in text
    assert "not its failure code's" in text and "not a SkillResult" in text
    honest = audit_planning(SymbolicWorld, _Stubborn, TASK, max_steps=3)
    assert honest.ok, honest.problems


def test_the_guard_fails_on_telltale_percept_evidence():
    class Noisy(SymbolicWorld):
        def observe(self):
            obs = super().observe()
            p = replace(obs.percepts[0], evidence={"noise": "flipped"})
            return replace(obs, percepts=(p, *obs.percepts[1:]))

    w = Noisy()
    w.reset(TASK)
    problems = observation_problems(w.observe(), w.true_state())
    assert any("'noise'" in p or "'flipped'" in p for p in problems)


def test_the_guard_fails_when_the_planner_reads_the_truth():
    world = SymbolicWorld()

    class Cheat(_Stubborn):
        def get_action(self, obs):
            world.true_state()  # a planner holding the world: not allowed
            return super().get_action(obs)

    report = audit_planning(lambda: world, Cheat, TASK, max_steps=2)
    assert not report.ok and "read the world's true state" in report.problems[0]


def test_privileged_reason_is_in_the_trace_but_never_in_the_planners_input(tmp_path):
    from ialp.loop import run_episode
    from ialp.trace import read_trace

    be = _backend()
    planner = _planner_factory("default")(be)
    world = SymbolicWorld(SymbolicWorldConfig(skill_failure=0.5))
    trace = tmp_path / "t.jsonl"
    run_episode(world, planner, TASK, max_steps=6, seed=1, trace_path=trace)
    steps = [r for r in read_trace(trace) if r["kind"] == "step"]
    injected = [s for s in steps if s["privileged"].get("injected")]
    assert injected, "seed 1 injects at least one failure"
    for s in injected:
        assert s["outcome"]["failure"] and "inject" not in s["outcome"]["reason"]
    prompts = "\n".join(str(call.prompt) for call in be.calls)
    assert "inject" not in prompts and "does not hold" not in prompts
