"""Promptable predicates: ``on``/``in`` from the LLM, ``holding``/``opened`` from a VLM or the
robot's own sensors. Both follow :class:`ialp.augment.predicates.Predicate`.

**on / in** (:class:`RelationPredicate`, batch: :func:`ask_relations`). The prompt is shaped
like the IALP paper's "on? or in?" prompt (in ialp's words): given the instruction and the
actions executed so far, what is the spatial relationship between two objects now; the answer
is one of ``on``, ``in`` or ``none`` (``none`` covers "no longer there", e.g. after a
successful grasp). The answer is not sampled: the three answers are **scored** as complete
replies (``Backend.score(..., include_end=True)``) and normalised into probabilities
``p(on) + p(in) + p(none) = 1``. The relation is the most probable answer; the fact
``(on a b)`` is true exactly when that answer is ``on`` (likewise ``in``), and its evidence
holds every probability and log-probability. One prompt answers both ``(on a b)`` and
``(in a b)``, so a batch costs one ``score`` call per object pair; the instruction and the
history come first, so a backend with a prefix cache evaluates them once per batch. A backend
that cannot score a chat (an OpenAI-compatible endpoint) is asked with a greedy ``generate``
call per pair instead; its answer is parsed, and ``method`` in the evidence says so.

**holding / opened** (:class:`SensedOrVisionPredicate`, batch: :func:`sense_or_ask`). With a
VLM (``context.vlm``) and a camera frame in the observation, the VLM is shown the image and
asked the paper's "holding?"/"open?" question; the answer is parsed as True/False (``vlm``
fact, evidence: the raw answer and its probability). Otherwise, or when the VLM answer cannot
be parsed or the VLM call fails, the world's sensor percept is used (``world-sensor:<mechanism>``
fact); the evidence then records why the VLM was not used and what it answered.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

from ialp.augment.plugin import PredicateContext
from ialp.errors import BackendError, ConfigError
from ialp.facts import Fact
from ialp.llm import Backend, Completion, Message, Scored
from ialp.observation import CameraFrame, Observation
from ialp.pddl.logic import Atom

__all__ = [
    "RELATIONS",
    "RELATION_ANSWERS",
    "RelationBatch",
    "RelationPredicate",
    "SensedOrVisionPredicate",
    "StateBatch",
    "YesNoPredicate",
    "ask_relations",
    "ask_yes_no",
    "parse_truth",
    "relation_prompt",
    "sense_or_ask",
    "vision_question",
]

RELATIONS = ("on", "in")
#: The answers scored for a pair, in this order.
RELATION_ANSWERS = ("on", "in", "none")
SENSED = ("holding", "opened")

RELATION_CONTEXT = """You track where things are for a robot, from its instruction and the \
actions it has executed since.

The instruction: {instruction}
The actions executed so far:
{history}"""

RELATION_QUESTION = """
What is the spatial relationship between {a} and {b} now? Answer "on" if {a} is on {b}, "in" \
if {a} is inside {b}, and "none" if neither. Return on, in or none only."""

HOLDING_QUESTION = (
    "Is the robot's arm holding the {obj} in the image? Return True or False only. If there "
    "is no {obj} in the image, return False."
)
OPENED_QUESTION = (
    "Is the {obj} in the image open? Return True or False only. If there is no {obj} in the "
    "image, return False."
)


def _words(name: str) -> str:
    return name.replace("_", " ")


def _history_text(history: Sequence[str], max_history: int) -> str:
    items = [str(h).strip() for h in history if str(h).strip()]
    if not items:
        return "(none yet)"
    shown = items[-max_history:] if max_history > 0 else []
    lines = [f"- {h}" for h in shown]
    if len(items) > len(shown):
        lines.insert(0, f"- ({len(items) - len(shown)} earlier actions not shown)")
    return "\n".join(lines)


def relation_prompt(
    instruction: str, history: Sequence[str], a: str, b: str, *, max_history: int = 20
) -> tuple[Message, ...]:
    """The relation prompt for the pair ``(a, b)`` (one user turn; the shared part first)."""
    if not isinstance(instruction, str) or not instruction.strip():
        raise ConfigError("the instruction must be a non-empty string")
    if isinstance(history, str):
        raise ConfigError("history is a list of strings such as '(grasp paper_box): succeeded'")
    context = RELATION_CONTEXT.format(
        instruction=instruction.strip(), history=_history_text(history, max_history)
    )
    return (Message("user", context + RELATION_QUESTION.format(a=_words(a), b=_words(b))),)


@dataclass(frozen=True)
class RelationBatch:
    """The answers of :func:`ask_relations`: one fact per asked atom (same order), the
    ``Scored`` results or completions used, and how many backend calls were made."""

    facts: tuple[Fact, ...]
    calls: int
    scored: tuple[Scored, ...] = ()
    completions: tuple[Completion, ...] = ()
    groups: tuple[tuple[Scored | Completion, ...], ...] = ()

    def completion_groups(self) -> tuple[tuple[Scored | Completion, ...], ...]:
        """What each backend call returned (three ``Scored`` for a scoring call, one
        ``Completion`` for a generate call), in call order."""
        return self.groups

    def to_dict(self) -> dict[str, Any]:
        return {
            "facts": [f.to_dict() for f in self.facts],
            "calls": self.calls,
            "scored": [s.to_dict() for s in self.scored],
            "completions": [c.to_dict() for c in self.completions],
        }


def _normalise(logprobs: Sequence[float]) -> list[float]:
    m = max(logprobs)
    if not math.isfinite(m):
        return [1.0 / len(logprobs)] * len(logprobs)
    w = [math.exp(lp - m) for lp in logprobs]
    total = sum(w)
    return [x / total for x in w]


_ANSWER = re.compile(r"^[\W_]*(on|in|none|neither|no)\b", re.I)


def _parse_relation(text: str) -> str | None:
    m = _ANSWER.match(text.strip())
    if not m:
        return None
    word = m.group(1).lower()
    return "none" if word in ("neither", "no") else word


def ask_relations(
    backend: Backend,
    instruction: str,
    history: Sequence[str],
    atoms: Sequence[Atom],
    *,
    method: Literal["auto", "score", "generate"] = "auto",
    max_history: int = 20,
    seed: int = 0,
) -> RelationBatch:
    """Answer many ``on``/``in`` atoms with one backend call per object pair.

    ``method``: ``score`` ranks the answers by log-probability (calibrated, see the module
    docstring); ``generate`` asks for a greedy answer and parses it (the probability is then
    the answer's own, not normalised against the others); ``auto`` scores and falls back to
    ``generate`` when the backend cannot score a chat.
    """
    if method not in ("auto", "score", "generate"):
        raise ConfigError(f"method must be auto, score or generate, got {method!r}")
    for atom in atoms:
        if not isinstance(atom, Atom) or atom.predicate not in RELATIONS or len(atom.args) != 2:
            raise ConfigError(
                f"ask_relations answers (on a b) and (in a b) atoms only, got {atom!s}"
            )
    pairs = list(dict.fromkeys(atom.args for atom in atoms))
    answers: dict[tuple[str, ...], dict[str, Any]] = {}
    scored_all: list[Scored] = []
    completions: list[Completion] = []
    groups: list[tuple[Scored | Completion, ...]] = []
    calls = 0
    use_score = method in ("auto", "score")
    fallback_reason: str | None = None
    for pair in pairs:
        prompt = relation_prompt(instruction, history, pair[0], pair[1], max_history=max_history)
        if use_score:
            try:
                scored = backend.score(prompt, list(RELATION_ANSWERS), include_end=True)
            except BackendError as e:
                if method == "score":
                    raise
                use_score = False
                fallback_reason = str(e)
            else:
                calls += 1
                scored_all.extend(scored)
                groups.append(tuple(scored))
                lps = [s.logprob for s in scored]
                probs = _normalise(lps)
                best = max(range(len(probs)), key=lambda i: (probs[i], -i))
                answers[pair] = {
                    "answer": RELATION_ANSWERS[best],
                    "p": dict(zip(RELATION_ANSWERS, probs, strict=True)),
                    "logprobs": dict(zip(RELATION_ANSWERS, lps, strict=True)),
                    "method": "score",
                }
                continue
        out = backend.generate(prompt, n=1, max_tokens=4, temperature=0.0, seed=seed)
        calls += 1
        completions.extend(out)
        groups.append(tuple(out))
        c = out[0]
        parsed = _parse_relation(c.text)
        entry: dict[str, Any] = {
            "answer": parsed,
            "raw": c.text,
            "p_answer": math.exp(c.logprob) if c.tokens else None,
            "method": "generate",
        }
        if fallback_reason is not None:
            entry["fallback_reason"] = fallback_reason
        if parsed is None:
            entry["error"] = f"cannot read {c.text!r} as on, in or none; taken as none"
        answers[pair] = entry
    facts = []
    for atom in atoms:
        info = answers[atom.args]
        value = info["answer"] == atom.predicate
        evidence = {"pair": list(atom.args), **info}
        if info["method"] == "score":
            evidence["p_true"] = info["p"][atom.predicate]
        facts.append(Fact(atom, value, "llm", evidence))
    return RelationBatch(tuple(facts), calls, tuple(scored_all), tuple(completions), tuple(groups))


def _need_llm(name: str, context: PredicateContext) -> None:
    if context.backend is None:
        raise ConfigError(f"the promptable predicate {name} needs an LLM: set context.backend")


@dataclass(frozen=True)
class RelationPredicate:
    """``on``/``in`` answered by ``context.backend`` from ``context.instruction`` and
    ``context.history`` (one ``score`` call; use :func:`ask_relations` for many atoms)."""

    name: str = "on"
    kind: Literal["promptable", "grounding"] = "promptable"
    max_history: int = 20

    def __post_init__(self) -> None:
        if self.name not in RELATIONS:
            raise ConfigError(
                f"RelationPredicate answers {' and '.join(RELATIONS)}, not {self.name!r}"
            )

    def evaluate(
        self, observation: Observation, args: tuple[str, ...], context: PredicateContext
    ) -> Fact:
        return self.evaluate_many(observation, [Atom(self.name, tuple(args))], context).facts[0]

    #: atoms of plugins with the same batch key are answered together (one call per pair)
    batch = "relations"

    def evaluate_many(
        self, observation: Observation, atoms: Sequence[Atom], context: PredicateContext
    ) -> RelationBatch:
        _need_llm(self.name, context)
        return ask_relations(
            context.backend,
            context.instruction,
            context.history,
            list(atoms),
            max_history=self.max_history,
        )


# -- any other promptable predicate: a yes/no question -------------------------------------

YES_NO_QUESTION = """
Is this true now: {sentence}? Answer yes or no."""
YES_NO_ANSWERS = ("yes", "no")


def ask_yes_no(
    backend: Backend,
    instruction: str,
    history: Sequence[str],
    atoms: Sequence[Atom],
    glosses: dict[str, str] | None = None,
    *,
    max_history: int = 20,
) -> RelationBatch:
    """Answer promptable atoms that have no prompt of their own (a domain's own predicates)
    by scoring "yes" against "no" after the instruction, the actions so far and the atom's
    English reading (the domain's ``gloss``, see :mod:`ialp.pddl.roles`)."""
    from ialp.augment.goal import gloss_goal

    if not isinstance(instruction, str) or not instruction.strip():
        raise ConfigError("the instruction must be a non-empty string")
    context = RELATION_CONTEXT.format(
        instruction=instruction.strip(), history=_history_text(history, max_history)
    )
    facts, scored_all, groups = [], [], []
    for atom in atoms:
        sentence = gloss_goal(atom, glosses or {}, speaker=None)
        prompt = (Message("user", context + YES_NO_QUESTION.format(sentence=sentence)),)
        scored = backend.score(prompt, list(YES_NO_ANSWERS), include_end=True)
        scored_all.extend(scored)
        groups.append(tuple(scored))
        probs = _normalise([x.logprob for x in scored])
        value = probs[0] > probs[1]
        facts.append(
            Fact(
                atom,
                value,
                "llm",
                {"question": sentence, "p_true": probs[0], "method": "score"},
                confidence=max(probs),
            )
        )
    return RelationBatch(tuple(facts), len(atoms), tuple(scored_all), (), tuple(groups))


@dataclass(frozen=True)
class YesNoPredicate:
    """A promptable predicate without a prompt of its own, asked as a yes/no question about
    its English reading (:func:`ask_yes_no`); the default for a domain's own promptable
    predicates."""

    name: str
    gloss: str = ""
    kind: Literal["promptable", "grounding"] = "promptable"
    batch = "yes-no"

    def evaluate(
        self, observation: Observation, args: tuple[str, ...], context: PredicateContext
    ) -> Fact:
        return self.evaluate_many(observation, [Atom(self.name, tuple(args))], context).facts[0]

    def evaluate_many(
        self, observation: Observation, atoms: Sequence[Atom], context: PredicateContext
    ) -> RelationBatch:
        _need_llm(self.name, context)
        glosses = {self.name: self.gloss} if self.gloss else {}
        return ask_yes_no(context.backend, context.instruction, context.history, atoms, glosses)


# -- holding / opened ------------------------------------------------------------------------


def vision_question(predicate: str, obj: str) -> str:
    """The VLM question for ``(holding obj)`` or ``(opened obj)``."""
    if predicate == "holding":
        return HOLDING_QUESTION.format(obj=_words(obj))
    if predicate == "opened":
        return OPENED_QUESTION.format(obj=_words(obj))
    raise ConfigError(f"no vision question for {predicate!r}; accepted: {', '.join(SENSED)}")


_TRUTH = re.compile(r"^[\W_]*(true|false|yes|no)\b", re.I)


def parse_truth(text: str) -> bool | None:
    """``True``/``False`` from an answer such as ``"True."`` or ``"false, ..."``; ``None``
    when the answer does not start with true, false, yes or no."""
    m = _TRUTH.match(text.strip())
    if not m:
        return None
    return m.group(1).lower() in ("true", "yes")


@dataclass(frozen=True)
class StateBatch:
    """The answers of :func:`sense_or_ask`: one fact per atom (same order), the VLM
    completions used and the number of VLM calls."""

    facts: tuple[Fact, ...]
    calls: int
    completions: tuple[Completion, ...] = ()

    def completion_groups(self) -> tuple[tuple[Completion, ...], ...]:
        """The completion of each VLM call, in call order."""
        return tuple((c,) for c in self.completions)

    def to_dict(self) -> dict[str, Any]:
        return {
            "facts": [f.to_dict() for f in self.facts],
            "calls": self.calls,
            "completions": [c.to_dict() for c in self.completions],
        }


def _sensor_fact(observation: Observation, atom: Atom, note: dict[str, Any]) -> Fact:
    """The sensor's percept as a fact; with none, False (closed world) from ``none``."""
    p = observation.percept(atom.predicate, atom.args)
    if p is None:
        return Fact(atom, False, "world-sensor:none", {**note, "note": "no sensor reading"})
    evidence = {"mechanism": p.mechanism, **dict(p.evidence), **note}
    return Fact(atom, p.value, f"world-sensor:{p.mechanism}", evidence, p.confidence)


def sense_or_ask(
    observation: Observation,
    atoms: Sequence[Atom],
    *,
    vlm: Backend | None = None,
    camera: str | None = None,
    seed: int = 0,
    max_tokens: int = 4,
) -> StateBatch:
    """Answer ``holding``/``opened`` atoms: by the VLM from the camera image when ``vlm`` is
    given and the observation has an RGB frame (``camera``: its name; ``None``: the first),
    otherwise from the sensor percepts. One VLM call per atom; the PNG is encoded once."""
    for atom in atoms:
        if not isinstance(atom, Atom) or atom.predicate not in SENSED or len(atom.args) != 1:
            raise ConfigError(
                f"sense_or_ask answers (holding x) and (opened x) atoms only, got {atom!s}"
            )
    frame: CameraFrame | None = observation.frame(camera) if vlm is not None else None
    skip: str | None = None
    png: bytes | None = None
    if vlm is None:
        pass
    elif frame is None:
        skip = (
            "the observation has no camera frame"
            if camera is None
            else f"the observation has no camera frame named {camera!r}"
        )
    elif frame.rgb is None:
        skip = f"camera {frame.name!r} has no RGB image"
    else:
        png = frame.png()
    facts: list[Fact] = []
    completions: list[Completion] = []
    calls = 0
    for atom in atoms:
        if vlm is None:
            facts.append(_sensor_fact(observation, atom, {}))
            continue
        if png is None or frame is None:
            facts.append(_sensor_fact(observation, atom, {"vlm_skipped": skip}))
            continue
        question = vision_question(atom.predicate, atom.args[0])
        prompt = (Message("user", question, image=png),)
        try:
            out = vlm.generate(prompt, n=1, max_tokens=max_tokens, temperature=0.0, seed=seed)
        except BackendError as e:
            calls += 1
            note = {"vlm_error": str(e), "llm_calls": 1}
            facts.append(_sensor_fact(observation, atom, note))
            continue
        calls += 1
        completions.extend(out)
        c = out[0]
        value = parse_truth(c.text)
        p_answer = math.exp(c.logprob) if c.tokens else None
        if value is None:
            note = {
                "vlm_answer": c.text,
                "vlm_p_answer": p_answer,
                "vlm_error": f"cannot read {c.text!r} as True or False",
                "llm_calls": 1,
            }
            facts.append(_sensor_fact(observation, atom, note))
            continue
        facts.append(
            Fact(
                atom,
                value,
                "vlm",
                {
                    "answer": c.text,
                    "p_answer": p_answer,
                    "camera": frame.name,
                    "question": question,
                    "llm_calls": 1,
                },
            )
        )
    return StateBatch(tuple(facts), calls, tuple(completions))


@dataclass(frozen=True)
class SensedOrVisionPredicate:
    """``holding``/``opened``: the VLM (``context.vlm``) on the camera image when there is
    one, else the robot's sensor (see :func:`sense_or_ask`)."""

    name: str = "holding"
    kind: Literal["promptable", "grounding"] = "promptable"
    camera: str | None = None

    def evaluate(
        self, observation: Observation, args: tuple[str, ...], context: PredicateContext
    ) -> Fact:
        """The VLM answers ``holding``/``opened`` (the predicates it has a question for);
        every other sensed predicate, and these without a VLM or a frame, come from the
        robot's sensor percept."""
        atom = Atom(self.name, tuple(args))
        if self.name not in SENSED or len(atom.args) != 1:
            return _sensor_fact(observation, atom, {})
        return sense_or_ask(observation, [atom], vlm=context.vlm, camera=self.camera).facts[0]
