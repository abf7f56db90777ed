"""A guard that the planner's side sees only what a robot could sense.

:func:`audit_planning` runs a planner in a world for a few steps and checks three things:

1. **The truth is fenced off.** While the planner decides (``get_action``) or learns an outcome
   (``update``), the world's :meth:`~ialp.world.base.World.true_state` raises
   :class:`TruthAccessError`.
2. **The world says only what a robot senses.** Every skill result is a plain
   :class:`~ialp.world.base.SkillResult` whose text is the canonical text of its failure code,
   and no text the world hands over (result, percept evidence, frame labels) names an atom of
   the true state that the observation does not report as a percept, or says a fault was
   injected or a percept flipped.
3. **The planner reads nothing else.** A fresh planner fed the recorded observations and
   results alone (a replay with no world behind it) makes the same decisions from the same
   prompts, facts and gate inputs. Anything the planner had read from somewhere else would show
   up as a difference.

Use it on your own world and planner: ``audit_planning(make_world, make_planner, task)``
returns the problems found (empty when the guard holds).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

from ialp.errors import IalpError
from ialp.llm import Backend
from ialp.pddl.model import State
from ialp.world.base import Observation, SkillResult, World, describe_failure

__all__ = [
    "AuditReport",
    "RecordingBackend",
    "TruthAccessError",
    "audit_planning",
    "observation_problems",
]

#: Words that give away privileged knowledge of a fault, wherever a world writes text.
TELLTALES = ("inject", "flipped", "noise", "true state", "ground truth", "p=")


class TruthAccessError(IalpError):
    """Raised when ground truth is read while the planner is working."""


class _Fence:
    """While closed, the world's ``true_state`` raises, whoever calls it (the method is
    replaced on the instance, so a planner holding its own reference to the world is caught
    too)."""

    def __init__(self, world: World) -> None:
        self.world = world

    @contextmanager
    def planner_working(self) -> Iterator[None]:
        def fenced() -> State:
            raise TruthAccessError("the planner's side read the world's true state")

        had = "true_state" in vars(self.world)
        before = vars(self.world).get("true_state")
        try:
            self.world.true_state = fenced  # type: ignore[method-assign]
        except AttributeError:  # pragma: no cover - a world with __slots__ cannot be fenced
            yield
            return
        try:
            yield
        finally:
            if had:
                self.world.true_state = before  # type: ignore[method-assign]
            else:
                del self.world.true_state  # type: ignore[attr-defined]


class RecordingBackend:
    """Wraps a backend and records the text of every prompt it is given (in order)."""

    def __init__(self, inner: Backend) -> None:
        self.inner = inner
        self.name = inner.name
        self.model = inner.model
        self.prompts: list[str] = []

    def _record(self, prompt: Any, extra: Sequence[str] = ()) -> None:
        if isinstance(prompt, str):
            text = prompt
        else:
            text = "\n".join(f"{m.role}: {m.content}" for m in prompt)
        self.prompts.append(text + ("\n#options: " + " | ".join(extra) if extra else ""))

    def generate(self, prompt: Any, **kw: Any) -> Any:
        self._record(prompt, kw.get("choices") or ())
        return self.inner.generate(prompt, **kw)

    def score(self, prefix: Any, continuations: Sequence[str], **kw: Any) -> Any:
        self._record(prefix, continuations)
        return self.inner.score(prefix, continuations, **kw)

    def __getattr__(self, name: str) -> Any:
        return getattr(self.inner, name)


@dataclass
class AuditReport:
    """What :func:`audit_planning` found; ``ok`` when nothing."""

    steps: int = 0
    problems: list[str] = field(default_factory=list)
    prompts: int = 0
    failed_skills: int = 0

    @property
    def ok(self) -> bool:
        return not self.problems


def _texts(obj: Any) -> Iterator[str]:
    if isinstance(obj, str):
        yield obj
    elif isinstance(obj, Mapping):
        for k, v in obj.items():
            yield str(k)
            yield from _texts(v)
    elif isinstance(obj, list | tuple | set | frozenset):
        for v in obj:
            yield from _texts(v)


def observation_problems(
    obs: Observation, truth: State, result: SkillResult | None = None
) -> list[str]:
    """What in ``obs`` (and the skill ``result`` that led to it) tells more than sensors can:
    non-canonical result text, telltale words, atoms of the true state that ``obs`` does not
    report as percepts."""
    problems: list[str] = []
    perceived = {(p.predicate, p.args) for p in obs.percepts}
    secret = [a for a in truth.atoms if (a.predicate, a.args) not in perceived]
    texts: list[tuple[str, str]] = []
    for r in (result, obs.last_result):
        if r is None:
            continue
        if type(r) is not SkillResult:
            problems.append(
                f"{r.action}: the skill result is a {type(r).__name__}, not a SkillResult"
            )
        canonical = (
            f"{r.failure}: {describe_failure(r.failure, r.about)}"
            if r.failure
            else SkillResult.reason.fget(r)  # type: ignore[attr-defined]
        )
        if r.reason != canonical:
            problems.append(
                f"{r.action}: the result's text is not its failure code's: {r.reason!r}"
            )
        texts.append((f"result of {r.action}", r.reason))
    for p in obs.percepts:
        texts += [(f"percept {p.predicate}{p.args}", t) for t in _texts(dict(p.evidence))]
    for f in obs.frames:
        texts += [(f"frame {f.name} labels", t) for t in _texts(dict(f.labels))]
    for where, text in texts:
        low = text.lower()
        for word in TELLTALES:
            if word in low:
                problems.append(f"{where}: says {word!r}: {text!r}")
        for atom in secret:
            if str(atom) in text:
                problems.append(f"{where}: names {atom} of the true state, not perceived: {text!r}")
    return problems


def _strip(obj: Any) -> Any:
    """A decision's record without wall-clock figures and prefix-cache accounting (which
    differ from run to run without saying anything about the world)."""
    if isinstance(obj, Mapping):
        return {
            k: _strip(v)
            for k, v in obj.items()
            if not (
                str(k).endswith("_s")
                or str(k) in ("seconds", "time", "stamp", "cached", "cached_tokens")
            )
        }
    if isinstance(obj, list | tuple):
        return [_strip(v) for v in obj]
    return obj


def _fingerprint(decision: Any) -> str:
    return json.dumps(
        _strip(
            {
                "decision": decision.to_dict(),
                "facts": [f.to_dict() for f in decision.facts],
                "augment": decision.augment,
            }
        ),
        sort_keys=True,
        default=str,
    )


def audit_planning(
    make_world: Callable[[], World],
    make_planner: Callable[[Backend | None], Any],
    task: Any,
    *,
    make_backend: Callable[[], Backend] | None = None,
    max_steps: int = 8,
    seed: int = 0,
) -> AuditReport:
    """Run ``make_planner(backend)`` in ``make_world()`` on ``task`` and check the guard (see
    the module docstring). ``make_backend`` makes the LLM (a fresh one per run, so the replay
    starts from the same backend state); ``None`` for planners without one."""
    report = AuditReport()
    world = make_world()
    fence = _Fence(world)
    backend = RecordingBackend(make_backend()) if make_backend else None
    planner = make_planner(backend)  # type: ignore[arg-type]
    observations: list[Observation] = []
    results: list[SkillResult] = []
    decisions: list[str] = []
    try:
        obs = world.reset(task, seed=seed)
        with fence.planner_working():
            planner.reset(task.instruction, obs)
        report.problems += observation_problems(obs, world.true_state())
        for _ in range(max_steps):
            observations.append(obs)
            try:
                with fence.planner_working():
                    decision = planner.get_action(obs)
            except TruthAccessError as e:
                report.problems.append(f"step {len(observations)}: get_action: {e}")
                break
            decisions.append(_fingerprint(decision))
            result = world.execute(decision.action)
            results.append(result)
            try:
                with fence.planner_working():
                    planner.update(result)
            except TruthAccessError as e:
                report.problems.append(f"step {len(observations)}: update: {e}")
                break
            if decision.action.name in ("stop", "alert"):
                report.problems += observation_problems(obs, world.true_state(), result)
                break
            obs = world.observe()
            report.problems += observation_problems(obs, world.true_state(), result)
    finally:
        world.close()
    report.steps = len(decisions)
    report.failed_skills = sum(not r.ok for r in results)
    first_prompts = list(backend.prompts) if backend else []
    report.prompts = len(first_prompts)
    # the replay: the same observations and results, no world at all
    replay_backend = RecordingBackend(make_backend()) if make_backend else None
    replay = make_planner(replay_backend)  # type: ignore[arg-type]
    if observations:
        replay.reset(task.instruction, observations[0])
    for i, obs in enumerate(observations):
        if i >= len(decisions):
            break
        d = replay.get_action(obs)
        if _fingerprint(d) != decisions[i]:
            report.problems.append(
                f"step {i + 1}: the planner decided differently from the observations alone: "
                "it read something the observation did not carry"
            )
            break
        if i < len(results):
            replay.update(results[i])
    if (
        replay_backend is not None
        and not report.problems
        and replay_backend.prompts != first_prompts
    ):
        report.problems.append("the prompts differ when the planner gets the observations alone")
    return report
