"""The goal of the PDDL problem, predicted by the LLM from the instruction.

The prompt follows the IALP paper's goal prompt (in ialp's words): the robot's name, the
domain's predicates, ``(and ...)``/``(or ...)`` allowed, "answer with the goal only", one
worked example given as a user/assistant exchange, then the instruction and the objects of the
task. The answer is parsed and checked with :func:`ialp.pddl.parse_goal` (predicates, arity,
objects, types); an invalid answer is shown back to the model with the parser's message and
asked again, up to ``max_attempts``; after that ``goal`` is ``None`` and the caller alerts.

With ``constrained=True`` the answer is generated under a GBNF grammar (:func:`goal_grammar`)
that admits only atoms of the domain's predicates over the given objects, arity- and
type-correct, combined with ``and``/``or``/``not`` up to a fixed depth, so it always parses.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

from ialp.errors import ConfigError, DomainError, ParseError
from ialp.llm import Backend, Completion, Message, Prompt
from ialp.pddl.logic import And, Atom, Formula, Not, Or
from ialp.pddl.model import Domain, TypedObject
from ialp.pddl.text import parse_goal

__all__ = [
    "GOAL_EXAMPLE",
    "GoalAttempt",
    "GoalGeneration",
    "gbnf_literal",
    "generate_goal",
    "goal_grammar",
    "goal_prompt",
    "predicate_lines",
]

ROBOT_NAME = "Tiago"

RULES = """You write the goal of a PDDL problem for a household robot named {robot}. Read the \
instruction and say, with the predicates below, what must be true once the instruction is \
carried out.

Predicates:
\"\"\"
{predicates}
\"\"\"

Join several conditions with (and ...), give alternatives with (or ...), and negate one with \
(not ...). Answer with the goal only: no explanation, no markdown code fence.

Here is an example.
Instruction: {example}"""

#: The worked example (its own objects, none of the tasks'): instruction and answer.
GOAL_EXAMPLE = (
    "Take the green mug from the desk and put it on the kitchen counter.",
    "(on green_mug kitchen_counter)",
)

TASK = """That was the example. Now yours.
Objects: {objects}
Instruction: {instruction}"""

REASK = """That goal cannot be used: {error}
Write the goal again with only the predicates and objects given, and nothing else."""


def gbnf_literal(text: str) -> str:
    """``text`` as a GBNF string literal."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def predicate_lines(domain: Domain, predicates: Iterable[str] | None = None) -> list[str]:
    """``(on ?obj - locatable ?base - locatable)`` for each predicate (domain order)."""
    names = list(domain.predicates) if predicates is None else list(predicates)
    out = []
    for name in names:
        params = domain.predicate(name)
        out.append("(" + " ".join([name, *(str(p) for p in params)]) + ")")
    return out


def _object_line(objects: Sequence[TypedObject]) -> str:
    return ", ".join(f"{o.name} ({o.type})" for o in objects)


def goal_prompt(
    instruction: str,
    domain: Domain,
    objects: Sequence[TypedObject],
    *,
    predicates: Iterable[str] | None = None,
    robot: str = ROBOT_NAME,
) -> tuple[Message, ...]:
    """The goal chat: rules and the example instruction, the example answer, the task."""
    if not isinstance(instruction, str) or not instruction.strip():
        raise ConfigError("the instruction must be a non-empty string")
    if not objects:
        raise ConfigError("the goal needs the task's objects; none were given")
    rules = RULES.format(
        robot=robot,
        predicates="\n".join(predicate_lines(domain, predicates)),
        example=GOAL_EXAMPLE[0],
    )
    task = TASK.format(objects=_object_line(objects), instruction=instruction.strip())
    return (
        Message("user", rules),
        Message("assistant", GOAL_EXAMPLE[1]),
        Message("user", task),
    )


def _rule_name(prefix: str, name: str, index: int) -> str:
    return f"{prefix}{index}-" + (re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-") or "x")


def goal_grammar(
    domain: Domain,
    objects: Sequence[TypedObject],
    *,
    predicates: Iterable[str] | None = None,
    max_args: int = 4,
) -> str:
    """GBNF for goals over ``objects``: typed atoms, ``not`` of an atom, and ``and``/``or``
    of up to ``max_args`` parts, nested at most two levels (e.g.
    ``(and (holding pill_box) (or (at user) (at door)))``)."""
    if not isinstance(max_args, int) or max_args < 1:
        raise ConfigError(f"max_args must be an integer >= 1, got {max_args!r}")
    pools = domain.objects_by_type(objects)
    names = list(domain.predicates) if predicates is None else list(predicates)
    type_rules: dict[str, str] = {}
    atoms: list[str] = []
    for name in names:
        params = domain.predicate(name)
        parts = [gbnf_literal("(" + name)]
        usable = True
        for p in params:
            if not pools.get(p.type):
                usable = False
                break
            rule = type_rules.setdefault(p.type, _rule_name("t", p.type, len(type_rules)))
            parts += [gbnf_literal(" "), rule]
        if usable:
            atoms.append(" ".join([*parts, gbnf_literal(")")]))
    if not atoms:
        raise ConfigError(
            "no predicate can be applied to the given objects (no object has the types the "
            f"predicates need); predicates: {', '.join(names)}; objects: {_object_line(objects)}"
        )
    more = f"{{1,{max_args}}}"
    lines = [
        "root ::= f2",
        f'f2 ::= lit | "(and" (" " f1){more} ")" | "(or" (" " f1){more} ")"',
        f'f1 ::= lit | "(and" (" " lit){more} ")" | "(or" (" " lit){more} ")"',
        'lit ::= atom | "(not " atom ")"',
        "atom ::= " + " | ".join(atoms),
    ]
    for t, rule in type_rules.items():
        lines.append(f"{rule} ::= " + " | ".join(gbnf_literal(n) for n in pools[t]))
    return "\n".join(lines) + "\n"


class GoalAttempt(NamedTuple):
    """One answer and why it was rejected (``error is None``: accepted)."""

    text: str
    error: str | None


@dataclass(frozen=True)
class GoalGeneration:
    """The result of :func:`generate_goal`.

    ``goal`` is the parsed goal, or ``None`` when every attempt failed (the caller alerts);
    ``text`` is the last answer; ``attempts`` has every answer in order with its error;
    ``completions`` every completion used; ``prompt`` the last conversation sent.
    """

    goal: Formula | None
    text: str
    attempts: tuple[GoalAttempt, ...]
    completions: tuple[Completion, ...]
    prompt: Prompt
    constrained: bool = False

    @property
    def ok(self) -> bool:
        return self.goal is not None

    def error(self) -> str | None:
        """Why the last attempt was rejected (``None`` when a goal was accepted)."""
        return None if self.goal is not None or not self.attempts else self.attempts[-1].error

    def completion_groups(self) -> tuple[tuple[Completion, ...], ...]:
        """The completions of each backend call (one call per attempt)."""
        return tuple((c,) for c in self.completions)

    def to_dict(self) -> dict[str, Any]:
        return {
            "goal": str(self.goal) if self.goal is not None else None,
            "text": self.text,
            "attempts": [{"text": a.text, "error": a.error} for a in self.attempts],
            "constrained": self.constrained,
            "completions": [c.to_dict() for c in self.completions],
        }


def _is_trivial(f: Formula) -> bool:
    return isinstance(f, And | Or) and not f.args


def _check_goal(
    text: str, domain: Domain, objects: Sequence[TypedObject]
) -> tuple[Formula | None, str | None]:
    try:
        goal = parse_goal(text, domain, objects)
    except (ParseError, DomainError) as e:
        return None, getattr(e, "reason", None) or str(e)
    if _is_trivial(goal):
        return None, "the goal is empty; it must say what has to be true, e.g. (on a b)"
    if not isinstance(goal, Atom | And | Or | Not):
        return None, "use only atoms combined with and, or and not"
    return goal, None


def generate_goal(
    backend: Backend,
    instruction: str,
    domain: Domain,
    objects: Sequence[TypedObject],
    *,
    max_attempts: int = 2,
    constrained: bool = True,
    seed: int = 0,
    temperature: float = 0.0,
    max_tokens: int = 256,
    predicates: Iterable[str] | None = None,
) -> GoalGeneration:
    """Ask ``backend`` for the goal of ``instruction`` over ``objects`` (one ``generate``
    call per attempt; an invalid answer is re-asked with the parser's message)."""
    if not isinstance(max_attempts, int) or max_attempts < 1:
        raise ConfigError(f"max_attempts must be an integer >= 1, got {max_attempts!r}")
    names = list(domain.predicates) if predicates is None else list(predicates)
    for name in names:
        domain.predicate(name)  # UnknownNameError with did-you-mean
    chat = list(goal_prompt(instruction, domain, objects, predicates=names))
    grammar = goal_grammar(domain, objects, predicates=names) if constrained else None
    attempts: list[GoalAttempt] = []
    completions: list[Completion] = []
    goal: Formula | None = None
    text = ""
    for k in range(max_attempts):
        prompt = tuple(chat)
        out = backend.generate(
            prompt,
            n=1,
            max_tokens=max_tokens,
            temperature=temperature,
            grammar=grammar,
            stop=() if constrained else ("\n\n",),
            seed=seed + k,
        )
        c = out[0]
        completions.extend(out)
        text = c.text
        goal, error = _check_goal(text, domain, objects)
        if goal is not None and predicates is not None:
            bad = sorted({a.predicate for a in _atoms(goal)} - set(names))
            if bad:
                goal, error = None, f"predicate(s) {', '.join(bad)} may not be used here"
        if goal is None and not c.complete:
            error = f"{c.issue}: {error}"
        attempts.append(GoalAttempt(text, error))
        if goal is not None:
            break
        chat += [
            Message("assistant", text if text.strip() else "(no answer)"),
            Message("user", REASK.format(error=error)),
        ]
    return GoalGeneration(
        goal, text, tuple(attempts), tuple(completions), prompt, constrained=constrained
    )


def _atoms(f: Formula) -> list[Atom]:
    if isinstance(f, Atom):
        return [f]
    if isinstance(f, Not):
        return _atoms(f.arg)
    if isinstance(f, And | Or):
        return [a for x in f.args for a in _atoms(x)]
    return []
