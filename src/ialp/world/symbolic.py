"""A symbolic world: the domain's own semantics as physics, with seeded faults.

It is the world the closed loop runs in before a 3D simulator exists, and the reference that
other worlds are compared with. Its "perception" reports each grounding predicate from the
true state, flipped with probability ``percept_noise``; its gripper and joint sensors report
``holding`` and ``opened``. A skill runs only when its preconditions truly hold, and then still
fails with probability ``skill_failure``. Durations are modelled (a fixed number of seconds per
skill, see :data:`NOMINAL_SECONDS`), and every result says so.

What the robot hears back is what its skill could sense (a code of
:data:`ialp.world.base.FAILURES` about the action's own arguments): a refused grasp of an
undetected object says ``not_seen``, an injected grasp failure says ``grasp_slipped``, exactly
as a real slip would. The precondition that really failed, whether the failure was injected and
which percepts were flipped are kept apart in :meth:`SymbolicWorld.privileged`, which only the
trace reads.
"""

from __future__ import annotations

import random
from collections.abc import Mapping
from dataclasses import dataclass, field
from itertools import product
from typing import Any

from ialp.errors import ConfigError
from ialp.facts import Fact
from ialp.pddl.logic import And, Atom, Formula, Not, Or
from ialp.pddl.model import GroundAction, State
from ialp.pddl.semantics import Semantics, describe_unmet
from ialp.tasks import Task
from ialp.world.base import Observation, SkillResult

__all__ = [
    "NOMINAL_SECONDS",
    "SymbolicWorld",
    "SymbolicWorldConfig",
    "make_symbolic_world",
    "sensed_failure",
]

#: Modelled duration of each skill, seconds, by phase.
NOMINAL_SECONDS: Mapping[str, tuple[str, float]] = {
    "move": ("navigation", 8.0),
    "scan": ("perception", 2.0),
    "grasp": ("manipulation", 25.0),
    "place": ("manipulation", 20.0),
    "insert": ("manipulation", 35.0),
    "lift": ("manipulation", 45.0),
    "pull": ("manipulation", 20.0),
    "push": ("manipulation", 15.0),
    "rotate": ("manipulation", 20.0),
    "reach": ("manipulation", 10.0),
    "adjust": ("navigation", 6.0),
}


#: The failure a skill senses when a precondition on this predicate does not hold
#: (positive: the atom is false; negated: the atom is true).
_FAILURE_OF: Mapping[tuple[str, bool], str] = {
    ("find", True): "no_path",
    ("at", True): "too_far",
    ("at", False): "already_there",
    ("detected", True): "not_seen",
    ("detected", False): "already_seen",
    ("graspable", True): "not_graspable",
    ("reachable", True): "not_in_reach",
    ("reachable", False): "already_seen",
    ("placeable", True): "no_free_surface",
    ("holding", True): "gripper_empty",
    ("holding", False): "gripper_full",
    ("opened", True): "already_closed",
    ("opened", False): "already_open",
}
#: What an injected (random) failure of each skill looks like: a fault the skill can sense.
_INJECTED: Mapping[str, str] = {
    "move": "blocked",
    "adjust": "blocked",
    "scan": "not_seen",
    "grasp": "grasp_slipped",
    "pull": "grasp_slipped",
    "rotate": "grasp_slipped",
    "push": "blocked",
    "reach": "not_in_reach",
    "place": "no_free_surface",
    "insert": "no_free_surface",
    "lift": "no_free_surface",
}


def sensed_failure(unmet: Formula) -> str:
    """The failure code a skill would sense for one unmet precondition.

    An implication or disjunction (``scan`` of something inside a closed drawer) is sensed as
    ``not_seen``: the camera simply does not find the object, and nothing says where it is."""
    if isinstance(unmet, Atom):
        return _FAILURE_OF.get((unmet.predicate, True), "blocked")
    if isinstance(unmet, Not) and isinstance(unmet.arg, Atom):
        return _FAILURE_OF.get((unmet.arg.predicate, False), "blocked")
    if isinstance(unmet, And) and unmet.args:
        return sensed_failure(unmet.args[0])
    if isinstance(unmet, Or):
        return "not_seen"
    return "blocked"


@dataclass(frozen=True)
class SymbolicWorldConfig:
    """``noisy_predicates``: the perceived predicates whose percepts ``percept_noise`` may
    flip (``None``: the domain's grounding predicates); checked against the task's domain at
    :meth:`SymbolicWorld.reset`."""

    skill_failure: float = 0.0
    percept_noise: float = 0.0
    noisy_predicates: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        for name in ("skill_failure", "percept_noise"):
            v = getattr(self, name)
            if not 0.0 <= v <= 1.0:
                raise ConfigError(f"{name} must be a probability in [0, 1], got {v}")


@dataclass
class SymbolicWorld:
    """The symbolic world (see the module docstring)."""

    config: SymbolicWorldConfig = field(default_factory=SymbolicWorldConfig)
    name: str = "symbolic"

    def __post_init__(self) -> None:
        self._base_config = self.config  # options of one reset do not outlive the episode
        self._task: Task | None = None
        self._state = State()
        self._sem: Semantics | None = None
        self._rng = random.Random(0)
        self._step = 0
        self._visited: list[str] = []
        self._last: SkillResult | None = None
        self._private: dict[str, Any] = {}
        self._private_obs: dict[str, Any] = {}

    # --- World protocol ---
    def reset(
        self,
        task: Task,
        *,
        seed: int | None = None,
        scene: str | None = None,
        options: Mapping[str, Any] | None = None,
    ) -> Observation:
        """Start ``task``; ``options`` override this world's :class:`SymbolicWorldConfig`
        fields for the episode (``skill_failure``, ``percept_noise``, ``noisy_predicates``).
        The symbolic world has no scenes: it is the task's own initial state."""
        if scene is not None:
            raise ConfigError(
                f"the symbolic world has no scenes (got {scene!r}): it runs the task's own "
                "initial state"
            )
        self.config = _config_with(self._base_config, options) if options else self._base_config
        self._check_noisy(task)
        self._task = task
        self._state = task.init
        self._sem = Semantics(task.domain, task.objects)
        self._rng = random.Random(seed if seed is not None else 0)
        self._step = 0
        self._visited = []
        self._last = None
        self._private = {}
        return self.observe()

    def observe(self) -> Observation:
        task = self._require()
        percepts = []
        flipped_atoms: list[str] = []
        noisy = set(
            task.domain.with_role("grounding")
            if self.config.noisy_predicates is None
            else self.config.noisy_predicates
        )
        for atom in self._perceivable(task):
            truth = atom in self._state
            value = truth
            flipped = False
            noise = self.config.percept_noise
            if atom.predicate in noisy and noise > 0 and self._rng.random() < noise:
                value, flipped = not truth, True
            role = task.domain.role(atom.predicate)
            kind = "perception" if role.role == "grounding" else "world-sensor"
            source = f"{kind}:{role.mechanism or atom.predicate}"
            evidence: dict[str, object] = {"simulated": True}
            if flipped:
                flipped_atoms.append(str(atom))
            if atom.predicate == "at":
                evidence["visited"] = list(self._visited[-3:])
            percepts.append(Fact(atom, value, source, evidence))
        self._private_obs = {"flipped_percepts": flipped_atoms}
        return Observation(
            step=self._step,
            objects=task.objects,
            percepts=tuple(percepts),
            visited=tuple(self._visited),
            last_result=self._last,
            world=self.name,
        )

    def execute(self, action: GroundAction) -> SkillResult:
        self._require()
        sem = self._sem
        if sem is None:  # pragma: no cover - set together with the task
            raise ConfigError("the symbolic world has no task: call reset(task) first")
        self._step += 1
        self._private = {}
        if action.name in ("stop", "alert"):
            res = SkillResult(action, True, ends_episode=True)
            self._last = res
            return res
        phase, seconds = NOMINAL_SECONDS.get(action.name, ("manipulation", 10.0))
        try:
            check = sem.check(self._state, action)
        except Exception as e:  # an action the world cannot even ground
            self._private = {"refused": f"not an action of this world: {e}"}
            res = SkillResult(action, False, "not_understood", modelled=True)
            self._last = res
            return res
        about = action.args[:1]
        if not check.ok:
            self._private = {
                "refused": "; ".join(describe_unmet(u) for u in check.unmet),
                "injected": False,
            }
            res = SkillResult(
                action, False, sensed_failure(check.unmet[0]), about,
                {phase: seconds * 0.1}, modelled=True,
            )  # fmt: skip
        elif self.config.skill_failure and self._rng.random() < self.config.skill_failure:
            self._private = {"injected": True, "p": self.config.skill_failure}
            res = SkillResult(
                action, False, _INJECTED.get(action.name, "blocked"), about,
                {phase: seconds}, modelled=True,
            )  # fmt: skip
        else:
            self._state = sem.apply(self._state, action)
            if action.name == "move":
                self._visited.append(action.args[0])
            res = SkillResult(action, True, durations={phase: seconds}, modelled=True)
        self._last = res
        return res

    def privileged(self) -> dict[str, Any]:
        """Ground truth about the last observation and execution, for the trace only (see the
        module docstring)."""
        return {**self._private_obs, **self._private}

    def true_state(self) -> State:
        return self._state

    def close(self) -> None:
        self._task = None

    # --- helpers ---
    def _require(self) -> Task:
        if self._task is None:
            raise ConfigError("the symbolic world has no task: call reset(task) first")
        return self._task

    def _check_noisy(self, task: Task) -> None:
        perceived = (*task.domain.with_role("grounding"), *task.domain.with_role("sensed"))
        for p in self.config.noisy_predicates or ():
            if p not in perceived:
                raise ConfigError(
                    f"noisy_predicates: {p!r} is not a perceived predicate of the domain "
                    f"{task.domain.name}; accepted: {', '.join(perceived) or 'none'}"
                )

    def _perceivable(self, task: Task) -> list[Atom]:
        """Every type-correct atom (distinct arguments) of the domain's grounding and sensed
        predicates over the task's objects, in the domain's order."""
        domain = task.domain
        pools = domain.objects_by_type(task.objects)
        out = []
        for pred in (*domain.with_role("grounding"), *domain.with_role("sensed")):
            params = domain.predicates[pred]
            for args in product(*(pools.get(p.type, ()) for p in params)):
                if len(set(args)) == len(args):
                    out.append(Atom(pred, tuple(args)))
        return out


def _config_with(config: SymbolicWorldConfig, options: Mapping[str, Any]) -> SymbolicWorldConfig:
    from dataclasses import fields, replace

    accepted = [f.name for f in fields(SymbolicWorldConfig)]
    unknown = sorted(set(options) - set(accepted))
    if unknown:
        raise ConfigError(
            f"symbolic world: unknown option(s) {', '.join(unknown)}; accepted: "
            + ", ".join(accepted)
        )
    opts = dict(options)
    if isinstance(opts.get("noisy_predicates"), str):
        opts["noisy_predicates"] = tuple(
            x.strip() for x in opts["noisy_predicates"].split(",") if x.strip()
        )
    for key in ("skill_failure", "percept_noise"):
        if key in opts and not isinstance(opts[key], int | float):
            raise ConfigError(f"symbolic world: {key} must be a number, got {opts[key]!r}")
    return replace(config, **opts)


def make_symbolic_world(
    skill_failure: float = 0.0,
    percept_noise: float = 0.0,
    noisy_predicates: tuple[str, ...] | str | None = None,
) -> SymbolicWorld:
    """The registry's factory (``WORLDS.make("symbolic", skill_failure=0.1)``)."""
    base = SymbolicWorldConfig()
    opts: dict[str, Any] = {
        "skill_failure": skill_failure,
        "percept_noise": percept_noise,
        "noisy_predicates": noisy_predicates,
    }
    return SymbolicWorld(_config_with(base, opts))
