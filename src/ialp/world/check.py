"""``check_world``: does a world keep the contract? (in the spirit of Gymnasium's ``check_env``)

Run it on your own world before running ialp in it::

    from ialp.world.check import check_world
    check_world(MyWorld(), get_task("place_box"))   # raises WorldCheckError listing problems

It resets the world twice with the same seed (the first observations must agree), observes,
executes an action whose preconditions cannot hold and one that ends the episode, and checks
the types and values handed back, that nothing the world says tells more than a robot senses
(:func:`ialp.world.guard.observation_problems`), and that ``close`` works.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ialp.errors import IalpError
from ialp.facts import Fact
from ialp.observation import FAILURES, Observation, SkillResult
from ialp.pddl.model import GroundAction, State
from ialp.pddl.semantics import Semantics
from ialp.world.base import World
from ialp.world.guard import observation_problems

__all__ = ["WorldCheckError", "check_world"]


class WorldCheckError(IalpError):
    """A world does not keep the contract; the message lists every problem found."""


def _observation(obs: Any, where: str, task: Any) -> list[str]:
    if not isinstance(obs, Observation):
        return [f"{where} returned {type(obs).__name__}, not an Observation"]
    out = []
    names = {o.name for o in task.objects}
    unknown = sorted({o.name for o in obs.objects} - names)
    if unknown:
        out.append(f"{where}: objects the task does not have: {', '.join(unknown)}")
    for p in obs.percepts:
        if not isinstance(p, Fact):
            out.append(f"{where}: a percept is a {type(p).__name__}, not a Fact")
        elif not p.source.startswith(("perception:", "world-sensor:", "privileged:")):
            out.append(
                f"{where}: percept {p.atom} has source {p.source!r}; a world reports "
                "perception:<mechanism>, world-sensor:<sensor> or privileged:<what>"
            )
    return out


def _infeasible_action(task: Any) -> GroundAction | None:
    """An action whose preconditions do not hold in the task's initial state."""
    sem = Semantics(task.domain, task.objects)
    for a in sem.ground_actions:
        if a.name not in ("stop", "alert") and not sem.is_applicable(task.init, a):
            return a
    return None


def check_world(world: World, task: Any, *, seed: int = 0) -> None:
    """Raise :class:`WorldCheckError` unless ``world`` keeps the World contract on ``task``."""
    problems: list[str] = []
    if not isinstance(world, World):
        missing = [
            m for m in ("reset", "observe", "execute", "true_state", "close")
            if not callable(getattr(world, m, None))
        ]  # fmt: skip
        raise WorldCheckError(
            f"{type(world).__name__} is not a World: missing {', '.join(missing) or 'name'}"
        )
    if not isinstance(getattr(world, "name", None), str) or not world.name:
        problems.append("the world has no name (a non-empty str attribute)")
    first = world.reset(task, seed=seed)
    problems += _observation(first, "reset()", task)
    again = world.reset(task, seed=seed)
    problems += _observation(again, "reset() again", task)
    if isinstance(first, Observation) and isinstance(again, Observation):
        if first.objects != again.objects or first.percepts != again.percepts:
            problems.append("two resets with the same seed gave different observations")
        if first.step != 0:
            problems.append(f"the first observation has step {first.step}, not 0")
    obs = world.observe()
    problems += _observation(obs, "observe()", task)
    truth = world.true_state()
    if not isinstance(truth, State):
        problems.append(f"true_state() returned {type(truth).__name__}, not a State")
    elif isinstance(obs, Observation):
        problems += [f"observe(): {p}" for p in observation_problems(obs, truth)]
    bad = _infeasible_action(task)
    if bad is not None:
        try:
            r = world.execute(bad)
        except Exception as e:  # a failed skill must be a result, not an exception
            problems.append(f"execute({bad}) raised {type(e).__name__}: {e}")
        else:
            if not isinstance(r, SkillResult):
                problems.append(f"execute({bad}) returned {type(r).__name__}, not a SkillResult")
            elif r.ok:
                problems.append(f"execute({bad}) succeeded though its preconditions do not hold")
            elif r.failure not in FAILURES:  # pragma: no cover - SkillResult refuses it
                problems.append(f"execute({bad}): unknown failure code {r.failure!r}")
            else:
                after = world.observe()
                problems += _observation(after, f"observe() after {bad}", task)
                if isinstance(after, Observation) and isinstance(truth, State):
                    problems += [
                        f"after {bad}: {p}"
                        for p in observation_problems(after, world.true_state(), r)
                    ]
    end = world.execute(GroundAction("stop"))
    if not isinstance(end, SkillResult) or not end.ends_episode:
        problems.append("execute((stop)) must return a SkillResult with ends_episode=True")
    priv = getattr(world, "privileged", None)
    if callable(priv) and not isinstance(priv(), Mapping):
        problems.append("privileged() must return a mapping")
    try:
        world.close()
    except Exception as e:
        problems.append(f"close() raised {type(e).__name__}: {e}")
    if problems:
        raise WorldCheckError(
            f"world {getattr(world, 'name', '?')!r} breaks the contract:\n- "
            + "\n- ".join(problems)
        )
