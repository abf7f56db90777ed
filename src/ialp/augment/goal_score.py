"""The goal chosen by scoring candidate goals, for small models (``score``, ``score-pmi``).

The candidates are every achievable atom over the task objects and the "carry X to Y"
conjunctions (:func:`goal_candidates`). ``score`` ranks them by their mean token
log-probability after the goal prompt; ``score-pmi`` reads each as an English sentence
(:func:`gloss_goal`, with the domain's glosses) and ranks it by how much the instruction raises
its likelihood: log p(sentence | instruction) - log p(sentence | no instruction).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from ialp.augment.goal_generate import GOAL_EXAMPLE, _check_goal, goal_prompt
from ialp.errors import ConfigError, UnknownNameError
from ialp.llm import Backend, Message
from ialp.pddl.logic import And, Atom, Formula, Not, Or, holds
from ialp.pddl.model import Domain, State, TypedObject

__all__ = [
    "PREDICATE_GLOSSES",
    "GoalSelection",
    "achievable_atoms",
    "gloss_goal",
    "gloss_prompt",
    "goal_candidates",
    "select_goal",
]


#: How each predicate of the room domain reads in English; ``{0}``, ``{1}`` are its arguments
#: spelled out ("blue_jacket" -> "the blue jacket", the speaker -> "you"). A predicate of
#: another domain that is not here reads "<name> holds for the <args>"; pass ``glosses`` to
#: :func:`select_goal` to give it a better reading.
PREDICATE_GLOSSES: dict[str, str] = {
    "on": "{0} is on {1}",
    "in": "{0} is in {1}",
    "holding": "the robot holds {0}",
    "opened": "{0} is open",
    "at": "the robot is at {0}",
    "find": "the robot knows a path to {0}",
    "detected": "the robot has detected {0}",
    "graspable": "{0} can be grasped",
    "reachable": "{0} is within reach",
    "placeable": "there is room to put something on {0}",
}

#: The object the instruction's "me" refers to (see ``ialp.augment.matching.PRONOUN_ALIASES``):
#: addressed as "you" in the English reading of a goal.
SPEAKER = "user"

NL_RULES = """A household robot is given an instruction. Say what is true once it has carried \
it out.
Instruction: {example}"""
NL_ANSWER = "Afterwards, {gloss}."
NL_TASK = "Instruction: {instruction}"
NL_NONE = "(none)"
_EXAMPLE_ATOM = Atom("on", ("green_mug", "kitchen_counter"))  # GOAL_EXAMPLE's answer


def _spell(name: str, speaker: str | None) -> str:
    return "you" if name == speaker else "the " + name.replace("_", " ")


def gloss_goal(
    goal: Formula,
    glosses: dict[str, str] | None = None,
    *,
    speaker: str | None = SPEAKER,
) -> str:
    """``(and (holding pill_box) (at user))`` -> "the robot holds the pill box and the robot
    is with you" (atoms joined with "and"/"or"; ``not`` reads "it is not so that ...")."""
    table = PREDICATE_GLOSSES if glosses is None else glosses
    if isinstance(goal, Atom):
        args = [_spell(a, speaker) for a in goal.args]
        template = table.get(goal.predicate)
        if template is None:
            return f"{goal.predicate.replace('_', ' ')} holds for " + " and ".join(args)
        try:
            text = template.format(*args)
        except IndexError as e:
            raise ConfigError(
                f"the gloss {template!r} of {goal.predicate!r} uses more arguments than the "
                f"predicate has ({len(args)})"
            ) from e
        return text.replace(" is at you", " is with you")
    if isinstance(goal, Not):
        return "it is not so that " + gloss_goal(goal.arg, glosses, speaker=speaker)
    if isinstance(goal, And | Or):
        word = " and " if isinstance(goal, And) else " or "
        return word.join(gloss_goal(x, glosses, speaker=speaker) for x in goal.args)
    raise ConfigError(f"cannot read {goal} as English: use atoms with and, or and not")


def gloss_prompt(instruction: str | None) -> tuple[Message, ...]:
    """The English goal chat: the rules with the worked example (its answer read in English),
    then ``instruction`` (``None``: the instruction-free prompt that calibrates the scores)."""
    example = GOAL_EXAMPLE[0]
    answer = NL_ANSWER.format(gloss=gloss_goal(_EXAMPLE_ATOM))
    task = NL_TASK.format(instruction=NL_NONE if instruction is None else instruction.strip())
    return (
        Message("user", NL_RULES.format(example=example)),
        Message("assistant", answer),
        Message("user", task),
    )


@dataclass(frozen=True)
class GoalSelection:
    """The goal chosen by scoring candidate goals with the LLM.

    ``candidates`` holds each candidate's PDDL text, its English reading (``""`` for the
    ``score`` method), its summed log-probability given the instruction and the value it was
    ranked by: the mean token log-probability (``score``) or the summed log-probability minus
    that without the instruction (``score-pmi``, the pointwise mutual information).
    """

    goal: Formula | None
    text: str
    candidates: tuple[tuple[str, str, float, float], ...]
    scored: tuple[Any, ...]
    prompt: tuple[Message, ...]
    method: str = "score"

    def ok(self) -> bool:
        return self.goal is not None

    def error(self) -> str | None:
        return None if self.goal is not None else "no achievable goal atom over the task objects"

    def completion_groups(self) -> tuple[tuple[Any, ...], ...]:
        return (self.scored,) if self.scored else ()

    def to_dict(self) -> dict[str, Any]:
        ranked = sorted(self.candidates, key=lambda c: -c[3])
        return {
            "method": self.method,
            "goal": None if self.goal is None else str(self.goal),
            "text": self.text,
            "candidates": [
                {"text": t, "english": e, "logprob": lp, "rank_by": v}
                for t, e, lp, v in ranked[:12]
            ],
            "n_candidates": len(self.candidates),
        }


def achievable_atoms(domain: Domain, objects: Sequence[TypedObject]) -> list[Atom]:
    """Ground atoms over ``objects`` that some action adds: the only atoms a goal can need
    that the robot could make true (``(on wooden_table black_table)`` is not among them)."""
    from ialp.pddl.semantics import semantics_for

    sem = semantics_for(domain, tuple(sorted(set(objects))))
    names = {o.name for o in objects}
    out: dict[Atom, None] = {}
    for a in sem.ground_actions:
        for eff in sem.info(a).effects:
            atom = eff.literal.atom
            if eff.literal.positive and set(atom.args) <= names:
                out.setdefault(atom)
    return sorted(out)


def goal_candidates(domain: Domain, objects: Sequence[TypedObject]) -> list[str]:
    """Candidate goals: every achievable atom, and every "carry X to Y" conjunction
    ``(and (holding X) (at Y))`` (the shape of "take X to me / to the door")."""
    atoms = [a for a in achievable_atoms(domain, objects) if a.predicate not in ("detected",)]
    texts = [str(a) for a in atoms]
    held = [a for a in atoms if a.predicate == "holding"]
    places = [a for a in atoms if a.predicate == "at"]
    for h in held:
        for p in places:
            if p.args[0] != h.args[0]:
                texts.append(f"(and {h} {p})")
    return texts


def select_goal(
    backend: Backend,
    instruction: str,
    domain: Domain,
    objects: Sequence[TypedObject],
    *,
    exclude: State | None = None,
    method: str = "score-pmi",
    glosses: dict[str, str] | None = None,
) -> GoalSelection:
    """Choose the goal among :func:`goal_candidates` by scoring them with the LLM.

    Candidates that already hold in ``exclude`` (the current state) are left out: an
    instruction asks for a change. ``method``:

    * ``score``: each candidate in PDDL after the goal prompt, one ``score`` call; the best
      mean token log-probability wins (length-normalised, so one- and two-atom goals compete);
    * ``score-pmi``: each candidate read as an English sentence (:func:`gloss_goal`) after an
      English goal prompt, scored with and without the instruction (two ``score`` calls); the
      best difference wins. The difference is what the instruction adds to a sentence's
      likelihood, so a tiny model's preference for short or frequent sentences cancels out.
    """
    if method not in ("score", "score-pmi"):
        raise UnknownNameError("goal scoring method", method, ("score", "score-pmi"))
    texts = goal_candidates(domain, objects)
    formulas: dict[str, Formula] = {}
    for t in texts:
        f, _ = _check_goal(t, domain, objects)
        if f is not None and (exclude is None or not holds(f, exclude.atoms)):
            formulas[t] = f
    texts = list(formulas)
    if method == "score":
        prompt = goal_prompt(instruction, domain, objects)
        if not texts:
            return GoalSelection(None, "", (), (), prompt, method)
        scored = tuple(backend.score(prompt, texts, include_end=True))
        cands = tuple((s.text, "", s.logprob, s.logprob / max(1, s.n_tokens)) for s in scored)
    else:
        prompt = gloss_prompt(instruction)
        if not texts:
            return GoalSelection(None, "", (), (), prompt, method)
        english = [gloss_goal(formulas[t], glosses) for t in texts]
        answers = [NL_ANSWER.format(gloss=e) for e in english]
        with_instruction = backend.score(prompt, answers, include_end=True)
        without = backend.score(gloss_prompt(None), answers, include_end=True)
        scored = (*with_instruction, *without)
        cands = tuple(
            (t, e, a.logprob, a.logprob - b.logprob)
            for t, e, a, b in zip(texts, english, with_instruction, without, strict=True)
        )
    best = max(cands, key=lambda c: c[3])
    return GoalSelection(formulas[best[0]], best[0], cands, scored, prompt, method)
