"""Instruction augmentation: the instruction and the robot's sensors become a PDDL problem
whose :init is the current state.

Once per episode (every step in ``faithful`` mode): the task objects are extracted from the
instruction by the LLM and matched to the objects the world reports with a text-embedding
model; the predicate/object pairs to check are decided; the goal is generated and validated.
Every step: grounding predicates are read from perception, ``holding``/``opened`` from a
vision-language model (when one is configured and a camera frame exists) or the robot's own
sensors, and ``on``/``in`` from the LLM — asked on the first step and, outside ``faithful``
mode, carried forward afterwards by the effects of the actions that succeeded (source
``belief``), so that a step only pays for what is new.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from ialp.augment.facts import Fact, state_of
from ialp.augment.predicates import PREDICATES, PredicateContext
from ialp.errors import UnknownNameError
from ialp.llm import Backend
from ialp.pddl.logic import Atom, Formula
from ialp.pddl.model import Domain, GroundAction, TypedObject
from ialp.pddl.semantics import semantics_for
from ialp.planner.core import PlanningContext
from ialp.world.base import Observation, SkillResult

__all__ = ["AugmentConfig", "Augmented", "Augmenter"]

PROMPTABLE_TEXT = ("on", "in")
PROMPTABLE_SENSED = ("holding", "opened")


@dataclass(frozen=True)
class AugmentConfig:
    """``faithful``: every prompt of the paper every step, nothing reused. ``checks``:
    ``default`` (every grounding predicate over the task objects, relations of the task
    objects) or ``llm`` (the paper's predicate-selection prompt). ``matcher``: ``minilm``
    (all-MiniLM-L6-v2 embeddings) or ``exact`` (lexical, for tests and debugging)."""

    faithful: bool = False
    constrained: bool = True
    checks: str = "default"
    matcher: str = "minilm"
    seed: int = 0

    def __post_init__(self) -> None:
        if self.checks not in ("default", "llm"):
            raise UnknownNameError("check selection", self.checks, ("default", "llm"))
        if self.matcher not in ("minilm", "exact"):
            raise UnknownNameError("object matcher", self.matcher, ("minilm", "exact"))


@dataclass(frozen=True)
class Augmented:
    """The result of augmenting one step."""

    context: PlanningContext | None
    facts: tuple[Fact, ...]
    record: dict[str, Any]
    llm_calls: int
    prompt_tokens: int
    cached_tokens: int
    completion_tokens: int
    seconds: float
    goal_error: str = ""


@dataclass
class _Usage:
    calls: int = 0
    prompt: int = 0
    cached: int = 0
    completion: int = 0

    def add(self, completions: Sequence[Any]) -> None:
        if not completions:
            return
        self.calls += 1
        first = completions[0]
        self.prompt += getattr(first, "prompt_tokens", getattr(first, "prefix_tokens", 0))
        self.cached += getattr(first, "cached_tokens", 0)
        self.completion += sum(
            getattr(c, "completion_tokens", getattr(c, "n_tokens", 0)) for c in completions
        )


@dataclass
class _Episode:
    instruction: str = ""
    objects: tuple[TypedObject, ...] = ()
    goal: Formula | None = None
    goal_error: str = ""
    checks: tuple[Atom, ...] = ()
    setup_record: dict[str, Any] = field(default_factory=dict)
    belief: dict[Atom, Fact] = field(default_factory=dict)
    history: list[str] = field(default_factory=list)
    last: str = ""
    asked_relations: bool = False


class Augmenter:
    """Builds the planner's :class:`PlanningContext` from observations (module docstring)."""

    def __init__(
        self,
        backend: Backend,
        domain: Domain,
        config: AugmentConfig | None = None,
        *,
        vlm: Backend | None = None,
        matcher: Any = None,
    ):
        self.backend = backend
        self.domain = domain
        self.config = config or AugmentConfig()
        self.vlm = vlm
        self._matcher = matcher
        self.ep = _Episode()

    # --- episode setup ---
    def _get_matcher(self) -> Any:
        if self._matcher is None:
            from ialp.augment.embed import ObjectMatcher, default_embedder

            self._matcher = ObjectMatcher(default_embedder(self.config.matcher))
        return self._matcher

    def reset(self, instruction: str, observation: Observation) -> None:
        self.ep = _Episode(instruction=instruction)

    def _setup(self, observation: Observation, usage: _Usage) -> dict[str, Any]:
        from ialp.augment.checks import default_checks, select_checks
        from ialp.augment.goal import generate_goal

        from ialp.augment.embed import task_objects
        from ialp.augment.objects import extract_objects

        cfg = self.config
        ep = self.ep
        record: dict[str, Any] = {}
        extraction = extract_objects(
            self.backend, ep.instruction, constrained=cfg.constrained, seed=cfg.seed
        )
        usage.add(extraction.completions)
        record["extraction"] = extraction.to_dict()
        matches = self._get_matcher().match(extraction.names(), observation.objects)
        record["matches"] = [m.to_dict() for m in matches]
        ep.objects = task_objects(matches)
        if cfg.checks == "llm":
            sel = select_checks(
                self.backend, ep.instruction, self.domain, ep.objects, seed=cfg.seed
            )
            usage.add(sel.completions)
            record["checks"] = sel.to_dict()
            ep.checks = tuple(sel.atoms) + tuple(
                default_checks(self.domain, ep.objects, extraction, grounding_only=True)
            )
        else:
            ep.checks = tuple(default_checks(self.domain, ep.objects, extraction))
        gen = generate_goal(
            self.backend,
            ep.instruction,
            self.domain,
            ep.objects,
            constrained=cfg.constrained,
            seed=cfg.seed,
        )
        for comps in gen.completion_groups():
            usage.add(comps)
        record["goal"] = gen.to_dict()
        ep.goal = gen.goal
        ep.goal_error = "" if gen.goal is not None else gen.error()
        ep.setup_record = record
        return record

    # --- per step ---
    def build(self, observation: Observation) -> Augmented:
        t0 = time.perf_counter()
        usage = _Usage()
        ep = self.ep
        record: dict[str, Any] = {"faithful": self.config.faithful}
        if self.config.faithful or (ep.goal is None and not ep.setup_record):
            record["setup"] = self._setup(observation, usage)
            record["setup_reused"] = False
        else:
            record["setup_reused"] = True
        if ep.goal is None:
            return Augmented(
                None, (), record, usage.calls, usage.prompt, usage.cached, usage.completion,
                time.perf_counter() - t0, goal_error=ep.goal_error,
            )  # fmt: skip
        facts = self._facts(observation, usage, record)
        state = state_of(facts)
        ctx = PlanningContext(
            ep.instruction, self.domain, ep.objects, state, ep.goal, ep.last or "none yet"
        )
        record["objects"] = [str(o) for o in ep.objects]
        record["goal"] = str(ep.goal)
        record["seconds"] = time.perf_counter() - t0
        return Augmented(
            ctx, tuple(facts), record, usage.calls, usage.prompt, usage.cached,
            usage.completion, record["seconds"],
        )  # fmt: skip

    def _facts(self, obs: Observation, usage: _Usage, record: dict[str, Any]) -> list[Fact]:
        from ialp.augment.promptable import SensedOrVisionPredicate, ask_relations

        ep = self.ep
        pctx = PredicateContext(
            instruction=ep.instruction,
            history=list(ep.history),
            backend=self.backend,
            vlm=self.vlm,
            belief=dict(ep.belief),
        )
        facts: list[Fact] = []
        relation_atoms: list[Atom] = []
        for atom in ep.checks:
            if atom.predicate in PROMPTABLE_TEXT:
                relation_atoms.append(atom)
            elif atom.predicate in PROMPTABLE_SENSED:
                plugin = SensedOrVisionPredicate(atom.predicate)
                fact = plugin.evaluate(obs, atom.args, pctx)
                usage.calls += int(fact.evidence.get("llm_calls", 0))
                facts.append(fact)
            elif atom.predicate in PREDICATES:
                facts.append(PREDICATES.make(atom.predicate).evaluate(obs, atom.args, pctx))
            else:
                raise UnknownNameError("predicate plugin", atom.predicate, PREDICATES.names())
        ask = self.config.faithful or not ep.asked_relations
        if relation_atoms and ask:
            rel = ask_relations(self.backend, ep.instruction, ep.history, relation_atoms)
            for comps in rel.completion_groups():
                usage.add(comps)
            ep.belief = {f.atom: f for f in rel.facts}
            ep.asked_relations = True
            record["relations"] = "asked"
        else:
            record["relations"] = "carried forward"
        for a in relation_atoms:
            facts.append(ep.belief.get(a) or Fact(a, False, "belief", {"note": "never asked"}))
        return facts

    def update(self, action: GroundAction, result: SkillResult, state_before: Any) -> None:
        """Record the outcome; carry ``on``/``in`` forward through the action's effects."""
        ep = self.ep
        outcome = "succeeded" if result.ok else f"failed: {result.reason}"
        ep.last = f"{action} {outcome}"
        ep.history.append(f"{action}: {outcome}")
        if not result.ok or action.name in ("stop", "alert") or state_before is None:
            return
        sem = semantics_for(self.domain, tuple(sorted(set(ep.objects))))
        try:
            after = sem.apply(state_before, action, check=False)
        except Exception:  # an action over objects outside the task: nothing to carry
            return
        new: dict[Atom, Fact] = {}
        for atom in ep.belief:
            value = atom in after.atoms
            new[atom] = Fact(atom, value, "belief", {"after": str(action)})
        ep.belief = new
