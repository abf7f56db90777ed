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

import logging
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from itertools import product
from typing import Any

from ialp.augment.context import PlanningContext
from ialp.augment.predicates import PREDICATES, PredicateContext
from ialp.errors import ConfigError, IalpError, UnknownNameError
from ialp.facts import Fact, state_of
from ialp.llm import Backend, Usage
from ialp.observation import Observation, SkillResult
from ialp.pddl.logic import Atom, Formula, Literal, atoms_of, holds
from ialp.pddl.model import Domain, GroundAction, TypedObject
from ialp.pddl.semantics import semantics_for

__all__ = [
    "MAX_INSTRUCTION_CHARS",
    "AugmentConfig",
    "Augmented",
    "Augmenter",
    "instruction_problem",
]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class AugmentConfig:
    """How the instruction is augmented.

    * ``faithful``: every prompt of the paper every step, nothing reused (implies
      ``checks='llm'``, ``goal='generate'`` and no ``goal_not_done``; giving another value
      for one of them together with ``faithful`` is an error);
    * ``checks``: ``default`` (every grounding predicate over the task objects, relations of
      the task objects) or ``llm`` (the paper's predicate-selection prompt);
    * ``goal``: ``read`` (the default: the instruction read with the domain's phrases, the
      relations it states taken as facts, the goal the first reachable reading of each request;
      ``score-pmi`` when the phrases find no request; see :mod:`ialp.augment.reading`),
      ``generate`` (the paper: the LLM writes the goal, grammar-constrained when
      ``constrained``; re-asked with the parser's error), ``score`` (every achievable goal
      atom and "carry X to Y" conjunction over the task objects is scored by the LLM after
      the same prompt, the best mean log-probability wins) or ``score-pmi`` (the
      same candidates read as English sentences, ranked by how much the instruction raises
      their likelihood; see :func:`ialp.augment.goal.select_goal`). Both scoring methods are
      for small models; ``ialp bench goals`` measures all three;
    * ``ground_instruction``: add the world objects that a phrase of the instruction names
      (embedding similarity >= 0.8) to those the LLM extracted;
    * ``goal_not_done``: before the first action, LLM-answered relations that would make the
      goal hold already are set false (the instruction asks for a change; a small model
      reads "put it on the shelf" as "it is on the shelf"); off with ``faithful``;
    * ``glosses``: ``(predicate, English template)`` pairs for ``score-pmi``, over
      :data:`ialp.augment.goal.PREDICATE_GLOSSES` (e.g. ``(("wiped", "{0} is clean"),)`` for a
      domain of your own);
    * ``matcher``: ``minilm`` (all-MiniLM-L6-v2) or ``lexical``/``exact`` (tests, debugging).
    """

    faithful: bool = False
    constrained: bool = True
    checks: str | None = None
    goal: str | None = None
    ground_instruction: bool = True
    goal_not_done: bool | None = None
    glosses: tuple[tuple[str, str], ...] = ()
    matcher: str = "minilm"
    seed: int = 0

    def __post_init__(self) -> None:
        from ialp.augment.goal import GOAL_METHODS

        # ``None``: the mode's own setting. ``faithful`` is the paper's every-step pipeline,
        # so a setting that contradicts it is refused rather than silently replaced.
        paper = {"checks": "llm", "goal": "generate", "goal_not_done": False}
        ours = {"checks": "default", "goal": "read", "goal_not_done": True}
        for key in paper:
            given = getattr(self, key)
            if given is None:
                object.__setattr__(self, key, (paper if self.faithful else ours)[key])
            elif self.faithful and given != paper[key]:
                raise ConfigError(
                    f"faithful runs the paper's prompts every step ({key} {paper[key]!r}); "
                    f"{key} {given!r} contradicts it: drop one of them"
                )
        if self.goal not in GOAL_METHODS:
            raise UnknownNameError("goal method", self.goal, GOAL_METHODS)
        if isinstance(self.glosses, dict):
            object.__setattr__(self, "glosses", tuple(self.glosses.items()))
        for pair in self.glosses:
            if not (
                isinstance(pair, tuple)
                and len(pair) == 2
                and all(isinstance(x, str) and x for x in pair)
            ):
                raise ConfigError(
                    f"glosses: {pair!r} is not a (predicate, English template) pair of strings"
                )
        if self.checks not in ("default", "llm"):
            raise UnknownNameError("check selection", self.checks, ("default", "llm"))
        if self.matcher not in ("minilm", "lexical", "exact"):
            raise UnknownNameError("object matcher", self.matcher, ("minilm", "lexical", "exact"))


@dataclass(frozen=True)
class Augmented:
    """The result of augmenting one step."""

    context: PlanningContext | None
    facts: tuple[Fact, ...]
    record: dict[str, Any]
    usage: Usage
    seconds: float
    goal_error: str = ""


#: The longest instruction read (longer ones end in an alert that says so): a robot command
#: is a sentence or two, and the prompts of the embedded models hold 2,048 tokens.
MAX_INSTRUCTION_CHARS = 2000


def instruction_problem(instruction: Any) -> str:
    """Why ``instruction`` cannot be read at all ("" when it can)."""
    if not isinstance(instruction, str) or not instruction.strip():
        return "the instruction is empty: say what the robot should do"
    if len(instruction) > MAX_INSTRUCTION_CHARS:
        return (
            f"the instruction is {len(instruction):,} characters long; at most "
            f"{MAX_INSTRUCTION_CHARS:,} are read: say what the robot should do in a sentence or two"
        )
    return ""


class _Tally:
    """Adds up the :class:`~ialp.llm.Usage` of the calls of one step."""

    def __init__(self) -> None:
        self.usage = Usage()

    def add(self, results: Sequence[Any]) -> None:
        if results:  # one backend call and what it returned
            self.usage += Usage.of_call(results)

    def calls(self, n: int) -> None:
        self.usage += Usage(calls=n)


@dataclass
class _Episode:
    instruction: str = ""
    objects: tuple[TypedObject, ...] = ()
    goal: Formula | None = None
    goal_error: str = ""
    checks: tuple[Atom, ...] = ()
    setup_record: dict[str, Any] = field(default_factory=dict)
    belief: dict[Atom, Fact] = field(default_factory=dict)
    predicted: dict[Atom, str] = field(default_factory=dict)  # grounding atoms from effects
    history: list[str] = field(default_factory=list)
    last: str = ""
    asked_relations: bool = False
    goal_pending: bool = False
    plugins: dict[str, Any] = field(default_factory=dict)
    reading: Any = None  # ialp.augment.reading.Reading, once read with the believed state
    world_objects: tuple[TypedObject, ...] = ()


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
            from ialp.augment.embed import default_embedder
            from ialp.augment.matching import ObjectMatcher

            self._matcher = ObjectMatcher(default_embedder(self.config.matcher))
        return self._matcher

    def reset(self, instruction: str, observation: Observation) -> None:
        self.ep = _Episode(instruction=instruction)

    def _setup(self, observation: Observation, usage: _Tally) -> dict[str, Any]:
        from ialp.augment.checks import default_checks, select_checks
        from ialp.augment.goal import generate_goal
        from ialp.augment.objects import extract_objects, ground_objects, instruction_objects

        cfg = self.config
        ep = self.ep
        record: dict[str, Any] = {}
        problem = instruction_problem(ep.instruction)
        if problem:
            ep.goal, ep.goal_error, ep.setup_record = None, problem, record
            return record
        extraction = extract_objects(
            self.backend, ep.instruction, constrained=cfg.constrained, seed=cfg.seed
        )
        usage.add(extraction.completions)
        record["extraction"] = extraction.to_dict()
        if not extraction.ok:
            ep.goal = None
            ep.goal_error = f"the task objects could not be extracted: {extraction.error}"
            ep.setup_record = record
            return record
        roles = ground_objects(extraction, observation.objects, self._get_matcher())
        record["matches"] = [m.to_dict() for m in roles.matches]
        ep.objects = roles.objects
        if cfg.ground_instruction:
            named, found = instruction_objects(
                ep.instruction, observation.objects, self._get_matcher()
            )
            record["instruction_matches"] = [m.to_dict() for m in found]
            extra = [o for o in named if o not in ep.objects]
            ep.objects = (*ep.objects, *extra)
        ep.world_objects = tuple(observation.objects)
        if cfg.goal == "read":
            from ialp.augment.reading import read_instruction

            first = read_instruction(
                ep.instruction, self.domain, observation.objects, self._get_matcher()
            )
            record["reading_objects"] = list(first.objects)
            if not first.objects and not first.requests:
                ep.goal = None
                ep.goal_error = (
                    "the instruction names nothing the robot can see or do (objects in view: "
                    + ", ".join(o.name for o in observation.objects)
                    + ")"
                )
                ep.setup_record = record
                return record
            # "on a table, any of the three": every table the mention leaves open; and the
            # runner-up a mention may mean ("my coat": the jacket, not the coat stand)
            said = {*first.objects, *(o for m in first.mentions for o in m.options)}
            said |= {m.second for m in first.mentions if m.second}
            named = [o for o in observation.objects if o.name in said]
            ep.objects = tuple(dict.fromkeys((*ep.objects, *named)))
        if not ep.objects:
            ep.goal = None
            ep.goal_error = "none of the extracted objects matches an object the world reports"
            ep.setup_record = record
            return record
        if cfg.checks == "llm":
            sel = select_checks(
                self.backend, ep.instruction, self.domain, ep.objects, seed=cfg.seed
            )
            usage.add(sel.completions)
            record["checks"] = sel.to_dict()
            grounding = default_checks(self.domain, ep.objects, roles, grounding_only=True)
            ep.checks = tuple(dict.fromkeys((*sel.atoms, *grounding)))
        else:
            ep.checks = tuple(default_checks(self.domain, ep.objects, roles))
        ep.checks = self._complete_checks(ep.checks, ep.objects)
        if cfg.goal in ("score", "score-pmi", "read"):
            ep.goal = None
            ep.goal_pending = True  # chosen once the current state is known (see build)
        else:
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
            ep.goal_error = "" if gen.goal is not None else (gen.error() or "invalid goal")
        ep.setup_record = record
        return record

    def _complete_checks(
        self, checks: Sequence[Atom], objects: Sequence[TypedObject]
    ) -> tuple[Atom, ...]:
        """Add what a robot always needs to know about its task objects, whatever roles the
        LLM gave them: the domain's unary sensed predicates (the room's ``holding`` of every
        item, ``opened`` of every openable object), its binary promptable predicates (``on``
        / ``in``) of every item with every other task object, and its unary promptable
        predicates of every object they fit (a domain's own, e.g. ``dirty``)."""
        d = self.domain
        extra: list[Atom] = []
        sensed = [p for p in d.with_role("sensed") if len(d.predicates[p]) == 1]
        relations = [p for p in d.with_role("promptable") if len(d.predicates[p]) == 2]
        unary_promptable = [p for p in d.with_role("promptable") if len(d.predicates[p]) == 1]

        def fits(pred: str, args: tuple[str, ...]) -> bool:
            params = d.predicates.get(pred)
            types = {o.name: o.type for o in objects}
            return (
                params is not None
                and len(params) == len(args)
                and all(d.is_subtype(types[a], p.type) for a, p in zip(args, params, strict=True))
            )

        grasp = d.actions.get("grasp")
        item_type = grasp.params[0].type if grasp and grasp.params else "object"
        items = [o for o in objects if d.is_subtype(o.type, item_type)]
        # what grasping makes true (the room's holding) is only asked of the items
        grasped = {
            e.atom.predicate
            for e in (grasp.effects if grasp else ())
            if isinstance(e, Literal) and e.positive
        }
        for o in objects:
            for pred in sensed:
                if fits(pred, (o.name,)):
                    if pred in grasped and o not in items:
                        continue
                    extra.append(Atom(pred, (o.name,)))
        for i in items:
            for o in objects:
                if o != i:
                    for pred in relations:
                        if fits(pred, (i.name, o.name)):
                            extra.append(Atom(pred, (i.name, o.name)))
        for o in objects:
            for pred in unary_promptable:
                if fits(pred, (o.name,)):
                    extra.append(Atom(pred, (o.name,)))
        # sensed predicates of other arities: every type-correct tuple (the world reports them)
        for pred in d.with_role("sensed"):
            n = len(d.predicates[pred])
            if n == 1:
                continue
            for combo in product(objects, repeat=n):
                args = tuple(o.name for o in combo)
                if len(set(args)) == n and fits(pred, args):
                    extra.append(Atom(pred, args))
        # relations are asked about items only: what a table stands on is not the task's
        item_names = {i.name for i in items}
        kept = [a for a in checks if a.predicate not in relations or a.args[0] in item_names]
        return tuple(dict.fromkeys((*kept, *extra)))

    # --- per step ---
    def build(self, observation: Observation) -> Augmented:
        t0 = time.perf_counter()
        usage = _Tally()
        ep = self.ep
        record: dict[str, Any] = {"faithful": self.config.faithful}
        if self.config.faithful or (ep.goal is None and not ep.setup_record):
            record["setup"] = self._setup(observation, usage)
            record["setup_reused"] = False
        else:
            record["setup_reused"] = True
        if ep.goal is None and not ep.goal_pending:
            return Augmented(
                None, (), record, usage.usage, time.perf_counter() - t0,
                goal_error=ep.goal_error,
            )  # fmt: skip
        facts = self._facts(observation, usage, record)
        state = state_of(facts)
        if (
            ep.goal_pending
            and self.config.goal == "read"
            and self._read_goal(state, record, observation, facts)
        ):
            return Augmented(
                None, tuple(facts), record, usage.usage, time.perf_counter() - t0,
                goal_error=ep.goal_error,
            )  # fmt: skip
        state = state_of(facts)
        if ep.goal_pending:
            from ialp.augment.goal import PREDICATE_GLOSSES, select_goal

            # a goal that already holds is no goal, but only what was sensed or perceived
            # tells: the relations the LLM answered come from the instruction itself, and a
            # small model reads "put it on the bookshelf" as "it is on the bookshelf"
            observed = state_of(f for f in facts if not f.source.startswith("llm"))
            sel = select_goal(
                self.backend,
                ep.instruction,
                self.domain,
                ep.objects,
                exclude=observed,
                method="score-pmi" if self.config.goal == "read" else self.config.goal,
                glosses={
                    **PREDICATE_GLOSSES,
                    **{p: r.gloss for p, r in self.domain.roles.items() if r.gloss},
                    **dict(self.config.glosses),
                },
            )
            for comps in sel.completion_groups():
                usage.add(comps)
            record["goal_selection"] = sel.to_dict()
            ep.goal, ep.goal_pending = sel.goal, False
            if ep.goal is None:
                ep.goal_error = sel.error() or "no goal"
                return Augmented(
                    None, tuple(facts), record, usage.usage, time.perf_counter() - t0,
                    goal_error=ep.goal_error,
                )  # fmt: skip
        goal = ep.goal  # set by the setup or by the selection above
        if goal is None:  # pragma: no cover - both paths return early without a goal
            raise IalpError("augmentation produced no goal")
        if self.config.goal_not_done and not ep.history and holds(goal, state.atoms):
            facts = self._not_done_yet(goal, facts, record)
            state = state_of(facts)
        confidence = {f.atom: f.confidence for f in facts if f.confidence < 1.0}
        ctx = PlanningContext(
            ep.instruction, self.domain, ep.objects, state, goal, ep.last or "none yet",
            confidence=confidence,
        )  # fmt: skip
        record["objects"] = [str(o) for o in ep.objects]
        record["goal"] = str(ep.goal)
        record["seconds"] = time.perf_counter() - t0
        return Augmented(
            ctx, tuple(facts), record, usage.usage, record["seconds"],
        )  # fmt: skip

    def _perceive_extra(
        self, extra: TypedObject, observation: Observation
    ) -> tuple[list[Atom], list[Fact]]:
        """The grounding and sensed checks of one more object, perceived now."""
        d = self.domain
        checks = []
        for pred in (*d.with_role("grounding"), *d.with_role("sensed")):
            params = d.predicates[pred]
            if len(params) == 1 and d.is_subtype(extra.type, params[0].type):
                checks.append(Atom(pred, (extra.name,)))
        pctx = PredicateContext(
            instruction=self.ep.instruction,
            history=list(self.ep.history),
            backend=self.backend,
            vlm=self.vlm,
            belief=dict(self.ep.belief),
        )
        facts = [self.plugin(a.predicate).evaluate(observation, a.args, pctx) for a in checks]
        return checks, facts

    def _read_goal(
        self,
        state: Any,
        record: dict[str, Any],
        observation: Observation,
        state_facts: list[Fact],
    ) -> bool:
        """The goal of the reading (``read``); True when the episode must alert (something
        named is missing, no reading is reachable). An instruction the phrases cannot read
        leaves the goal pending for ``score-pmi``."""
        from ialp.augment.goal_choice import choose_goal

        ep = self.ep
        reading = self._reading(state)
        chosen = choose_goal(reading, self.domain, ep.objects, state)
        if _shortfall(chosen) and not chosen.unread and not reading.missing:
            # a goal may need an object the instruction does not name (somewhere to put
            # the book down, "anywhere except the black table"): the first world object
            # that makes more of the reading reachable joins
            for extra in ep.world_objects:
                if extra in ep.objects:
                    continue
                checks, facts = self._perceive_extra(extra, observation)
                more = state_of([*state_facts, *facts])
                trial = choose_goal(reading, self.domain, (*ep.objects, extra), more)
                if trial.goal is not None and _shortfall(trial) < _shortfall(chosen):
                    ep.objects = (*ep.objects, extra)
                    # its relations too, so that what the actions do to them is tracked
                    ep.checks = self._complete_checks((*ep.checks, *checks), ep.objects)
                    state_facts.extend(facts)
                    record["objects_added_for_goal"] = [extra.name]
                    chosen = trial
                    break
        record["goal_reading"] = chosen.to_dict()
        if chosen.goal is not None:
            ep.goal, ep.goal_pending = chosen.goal, False
            return False
        if chosen.unread:
            record["goal_fallback"] = "score-pmi: " + chosen.error
            return False
        ep.goal, ep.goal_pending, ep.goal_error = None, False, chosen.error
        return True

    def _reading(self, state: Any) -> Any:
        """The instruction read against the believed ``state`` (once per episode)."""
        from ialp.augment.reading import read_instruction

        ep = self.ep
        if ep.reading is None:

            def read(believed: Any) -> Any:
                return read_instruction(
                    ep.instruction,
                    self.domain,
                    ep.world_objects or ep.objects,
                    self._get_matcher(),
                    state=believed,
                    task_objects=ep.world_objects or ep.objects,
                    unseen=[o for o in ep.world_objects if o not in ep.objects],
                )

            ep.reading = read(state)
            told = self._told(ep.reading, state)
            if told is not None:
                # "the pill box is in the drawer - take it out": what the instruction says is
                # so now is what "out" is out of (the relations are asked after the reading)
                ep.reading = read(told)
        return ep.reading

    def _told(self, reading: Any, state: Any) -> Any:
        """``state`` with the first reading of each relation ``reading`` states, or None when
        it states none that the state lacks."""
        from ialp.pddl.model import State
        from ialp.pddl.text import parse_goal

        atoms = set(state.atoms)
        firsts = [st.readings[0] for st in reading.statements if st.readings]
        firsts += [texts[0] for _, texts in reading.presupposed()]
        for text in firsts:
            try:
                atom = parse_goal(text, self.domain, self.ep.world_objects)
            except IalpError:
                continue
            if isinstance(atom, Atom) and atom not in atoms:
                atoms.add(atom)
        return State.of(atoms) if atoms != set(state.atoms) else None

    def _stated(
        self, asked: Sequence[Atom], facts: list[Fact], record: dict[str, Any]
    ) -> tuple[list[Fact], list[Atom], dict[str, tuple[Atom, ...]]]:
        """Relations the instruction states, and those it requests (so not true yet), as
        facts of source ``instruction``; returns them, the atoms still to ask the LLM, and
        the statements with several readings ("from the drawer": on or in?) for the LLM's
        answers to decide."""
        from ialp.pddl.text import parse_goal

        ep = self.ep
        reading = self._reading(state_of(facts))
        names = {o.name for o in ep.objects}
        stated: dict[str, tuple[Atom, ...]] = {}
        # what it says is so, then what its requests to end a relation take as so ("clear
        # the box off the wooden table": it is on the table now)
        told = [(st.subject, st.readings) for st in reading.statements]
        for subject, texts in (*told, *reading.presupposed()):
            atoms = []
            for text in texts:
                try:
                    f = parse_goal(text, self.domain, ep.objects)
                except IalpError:
                    continue
                if isinstance(f, Atom) and set(f.args) <= names:
                    atoms.append(f)
            if atoms:
                stated.setdefault(subject, tuple(atoms))
        for subject, atom in self._kept(reading, names):
            # "leave the pill box inside it": nothing puts it there, so it is there now
            stated.setdefault(subject, (atom,))
        requested = reading.requested_atoms()
        out: list[Fact] = []
        rest: list[Atom] = []
        ambiguous = {s: a for s, a in stated.items() if len(a) > 1}
        for atom in asked:
            subject = atom.args[0] if atom.args else ""
            options = stated.get(subject)
            if options is not None and len(options) == 1:
                value = atom == options[0]
                why = "stated" if value else _ANOTHER
                out.append(Fact(atom, value, "instruction", {"relation": why}))
            elif options is not None:
                rest.append(atom)  # the LLM's answers choose among the stated readings
            elif str(atom) in requested:
                out.append(
                    Fact(atom, False, "instruction", {"relation": "requested, so not true yet"})
                )
            else:
                rest.append(atom)
        record["stated_relations"] = {s: [str(a) for a in v] for s, v in stated.items()}
        return out, rest, ambiguous

    def _kept(self, reading: Any, names: set[str]) -> list[tuple[str, Atom]]:
        """Relations a request to leave or keep something somewhere ("leave the pill box in
        the drawer", "keep the book on the shelf") asks for that no action of the domain can
        make true: the request can only mean that they hold now. Per request, its subject and
        the first such reading."""
        from ialp.pddl.semantics import semantics_for
        from ialp.pddl.text import parse_goal

        ep = self.ep
        out: list[tuple[str, Atom]] = []
        added: set[Atom] | None = None
        for r in reading.requests:
            clause = reading.clauses[r.clause] if r.clause < len(reading.clauses) else None
            words = set(clause.words) if clause is not None else set()
            if r.alternative or r.phrase.startswith(("[", "not:")) or not words & _KEEPING:
                continue
            for text in r.readings:
                try:
                    f = parse_goal(text, self.domain, ep.objects)
                except IalpError:
                    continue
                if not isinstance(f, Atom) or not set(f.args) <= names:
                    continue
                if added is None:
                    sem = semantics_for(self.domain, tuple(sorted(set(ep.objects))))
                    added = {
                        e.literal.atom
                        for a in sem.ground_actions
                        for e in sem.info(a).effects
                        if e.literal.positive
                    }
                if f not in added:
                    out.append((f.args[0], f))
                    break
        return out

    def _not_done_yet(self, goal: Formula, facts: list[Fact], record: dict[str, Any]) -> list[Fact]:
        """Before the first action the goal cannot hold yet (an instruction asks for a
        change): the LLM's relations that say it does are read off the instruction, so they
        are set false, with the reason in their evidence and the trace."""
        goal_atoms = set(atoms_of(goal))
        out, overridden = [], []
        for f in facts:
            if f.source == "llm" and f.value and f.atom in goal_atoms:
                f = Fact(
                    f.atom,
                    False,
                    "llm",
                    {**f.evidence, "overridden": "the instruction asks for it: not true yet"},
                )
                self.ep.belief[f.atom] = f
                overridden.append(str(f.atom))
            out.append(f)
        record["overridden"] = overridden
        return out

    def plugin(self, predicate: str) -> Any:
        """The plugin that answers ``predicate``: the one registered under its name in
        :data:`~ialp.augment.predicates.PREDICATES`, else the default for its role in the
        domain's metadata (grounding: the perception percept; sensed: the robot's sensor or
        a VLM; promptable: a yes/no question to the LLM). Made once per episode."""
        plugins = self.ep.plugins
        if predicate in plugins:
            return plugins[predicate]
        from ialp.augment.predicates import PerceptPredicate
        from ialp.augment.promptable import SensedOrVisionPredicate, YesNoPredicate

        role = self.domain.role(predicate)
        if predicate in PREDICATES:
            plugin: Any = PREDICATES.make(predicate)
        elif role.role == "grounding":
            plugin = PerceptPredicate(predicate)
        elif role.role == "sensed":
            plugin = SensedOrVisionPredicate(predicate)
        else:
            if not role.declared:
                log.warning(
                    "predicate %s of domain %s has no role in its metadata: asked of the LLM "
                    "as a yes/no question (declare it in %s.roles.toml)",
                    predicate,
                    self.domain.name,
                    self.domain.name,
                )
            plugin = YesNoPredicate(predicate, role.gloss)
        setup = getattr(plugin, "setup", None)
        if callable(setup):  # the plugin's lifecycle: once per episode
            setup(self.domain, self.ep.objects)
        plugins[predicate] = plugin
        return plugin

    def _facts(self, obs: Observation, usage: _Tally, record: dict[str, Any]) -> list[Fact]:
        """Every check through its plugin: perceived and sensed ones every step, promptable
        ones asked once (every step with ``faithful``) in batches — atoms of plugins with the
        same ``batch`` key in one call per group — and carried forward by belief after."""
        ep = self.ep
        pctx = PredicateContext(
            instruction=ep.instruction,
            history=list(ep.history),
            backend=self.backend,
            vlm=self.vlm,
            belief=dict(ep.belief),
            predicted=dict(ep.predicted),
        )
        facts: list[Fact] = []
        asked: list[Atom] = []
        for atom in ep.checks:
            if self.domain.role(atom.predicate).role == "promptable":
                asked.append(atom)
                continue
            fact = self.plugin(atom.predicate).evaluate(obs, atom.args, pctx)
            usage.calls(int(fact.evidence.get("llm_calls", 0)))
            facts.append(fact)
        told: list[Fact] = []
        ambiguous: dict[str, tuple[Atom, ...]] = {}
        to_ask = asked
        if self.config.goal == "read" and asked and not ep.asked_relations:
            told, to_ask, ambiguous = self._stated(asked, facts, record)
        if asked and (self.config.faithful or not ep.asked_relations):
            groups: dict[Any, tuple[Any, list[Atom]]] = {}
            for atom in to_ask:
                plugin = self.plugin(atom.predicate)
                key = getattr(plugin, "batch", None) or (id(plugin),)
                groups.setdefault(key, (plugin, []))[1].append(atom)
            answered: list[Fact] = []
            for plugin, atoms in groups.values():
                many = getattr(plugin, "evaluate_many", None)
                if callable(many):
                    batch = many(obs, atoms, pctx)
                    for comps in batch.completion_groups():
                        usage.add(comps)
                    answered.extend(batch.facts)
                else:
                    answered.extend(plugin.evaluate(obs, a.args, pctx) for a in atoms)
            answered = _exclusive_support(answered)
            answered = _choose_stated(answered, ambiguous)
            ep.belief = {f.atom: f for f in (*answered, *told)}
            ep.asked_relations = True
            record["relations"] = "asked"
        else:
            record["relations"] = "carried forward"
        for a in asked:
            facts.append(ep.belief.get(a) or Fact(a, False, "belief", {"note": "never asked"}))
        return facts

    def update(self, action: GroundAction, result: SkillResult, state_before: Any) -> None:
        """Record the outcome; carry ``on``/``in`` forward through the action's effects, and
        keep the grounding atoms the effects predict (``predicted``) for percepts that could
        not look. A failed action withdraws the predictions about its own arguments."""
        ep = self.ep
        outcome = "succeeded" if result.ok else f"failed: {result.reason}"
        ep.last = f"{action} {outcome}"
        ep.history.append(f"{action}: {outcome}")
        if not result.ok:
            ep.predicted = {
                a: by for a, by in ep.predicted.items() if not set(a.args) & set(action.args)
            }
        if not result.ok or action.name in ("stop", "alert") or state_before is None:
            return
        sem = semantics_for(self.domain, tuple(sorted(set(ep.objects))))
        try:
            after = sem.apply(state_before, action, check=False)
        except Exception:  # an action over objects outside the task: nothing to carry
            return
        grounding = set(self.domain.with_role("grounding"))
        ep.predicted = {
            a: ep.predicted.get(a, str(action))
            for a in after.atoms
            if a.predicate in grounding and (a not in state_before.atoms or a in ep.predicted)
        }
        new: dict[Atom, Fact] = {}
        promptable = set(self.domain.with_role("promptable"))
        tracked = [*ep.belief, *(a for a in ep.checks if a.predicate in promptable)]
        for atom in dict.fromkeys(tracked):
            value = atom in after.atoms
            new[atom] = Fact(atom, value, "belief", {"after": str(action)})
        ep.belief = new


def _shortfall(chosen: Any) -> int:
    """How much of a reading a goal choice could not keep: no goal at all, each request none
    of whose readings is reachable, each one dropped because it cannot hold together with a
    later one over the objects at hand."""
    from ialp.augment.goal_choice import CLASH

    clashes = sum(1 for _, why in chosen.rejected if why.startswith(CLASH))
    return (chosen.goal is None) + len(chosen.unmet) + clashes


def _exclusive_support(facts: Sequence[Fact]) -> list[Fact]:
    """An item rests on or in one thing at most. Per item, keep the single relation whose
    answer the LLM scored highest across all partners (if it was that pair's most probable
    answer, "none" included) and make the others false. This compares the model's answers
    with each other rather than trusting each in isolation, which a small model's
    near-constant "on" needs."""
    by_subject: dict[str, list[Fact]] = {}
    out: list[Fact] = []
    for f in facts:
        if "pair" not in f.evidence:  # not a support relation (a yes/no answer, a plugin's)
            out.append(f)
            continue
        by_subject.setdefault(f.atom.args[0], []).append(f)
    for group in by_subject.values():
        best: Fact | None = None
        best_lp = -math.inf
        for f in group:
            lp = f.evidence.get("logprobs", {}).get(f.atom.predicate)
            p = f.evidence.get("p", {})
            mine = p.get(f.atom.predicate, 0.0)
            # the pair's answer must be this relation: "in" never stands in for an "on" the
            # instruction says is not so yet ("put the book on the table")
            others = [v for k, v in p.items() if k != f.atom.predicate]
            beats_none = mine > p.get("none", 0.0) and all(mine >= v for v in others)
            if lp is not None and beats_none and lp > best_lp:
                best, best_lp = f, lp
        if best is None:  # no scores (e.g. a generated answer): keep the answers as given
            out.extend(group)
            continue
        for f in group:
            value = f is best
            ev = {**f.evidence, "exclusive_support": "kept" if value else "dropped"}
            out.append(Fact(f.atom, value, f.source, ev))
    return out


_ANOTHER = "one support per object: the instruction states another"

#: Verbs of a request to leave something as it is (see :meth:`Augmenter._kept`).
_KEEPING = frozenset({"leave", "keep", "stay", "stays", "remain", "remains", "staying"})


def _choose_stated(facts: Sequence[Fact], stated: dict[str, tuple[Atom, ...]]) -> list[Fact]:
    """For an object the instruction says is "from" something (on it or in it), the reading
    the LLM scored higher is true and every other relation of the object false."""
    if not stated:
        return list(facts)

    def score(f: Fact | None) -> float:
        if f is None:
            return -math.inf
        lp = f.evidence.get("logprobs", {}).get(f.atom.predicate)
        return lp if isinstance(lp, int | float) else -math.inf

    by_atom = {f.atom: f for f in facts}
    out = []
    chosen = {s: max(opts, key=lambda a: score(by_atom.get(a))) for s, opts in stated.items()}
    for f in facts:
        subject = f.atom.args[0] if f.atom.args else ""
        if subject in chosen:
            value = f.atom == chosen[subject]
            why = "stated; the LLM's answer chose the relation" if value else _ANOTHER
            f = Fact(f.atom, value, "instruction", {**f.evidence, "relation": why})
        out.append(f)
    return out
