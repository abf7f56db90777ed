"""The planner's conversation, shaped as in the IALP paper (role, domain, an example problem,
then per step the instruction, the last action and the current PDDL problem), in ialp's own
words. The static part comes first so that a backend with a prefix cache evaluates it once.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ialp.llm import Message
from ialp.pddl.model import Domain
from ialp.pddl.writer import write_domain

__all__ = ["EXAMPLE_PROBLEM", "PlannerPrompt", "WorkedExample", "feedback_message"]

ROLE = (
    "You control a mobile robot with two arms in a home. You read a household instruction and "
    "a description of the current situation, and you answer with the one robot action to do "
    "next."
)

ENVIRONMENT = """The situation is described in PDDL (the Planning Domain Definition Language).
This is the domain: its :action blocks are everything the robot can do.
\"\"\"
{domain}\"\"\"

Each step you get a PDDL problem for this domain. Its :init block is the state NOW (what the
robot currently perceives and knows), not the state at the start of the task; its :goal block
is what the instruction asks for. An action can be done only if all its preconditions hold in
:init. Rules:
- answer with one action in PDDL form, for example (move paper_box), and nothing else;
- answer (stop) when the goal already holds in :init;
- answer (adjust OBJECT) when the robot is at a detected object that is not reachable;
- answer (alert) when no action can make progress, e.g. when there is no path to the object.

Here is an example problem:
\"\"\"
{example}\"\"\""""

EXAMPLE_PROBLEM = """(define (problem example)
    (:domain room)
    (:objects
        mug - portable
        kitchen_counter sofa_table - surface
    )
    (:init
        (on mug kitchen_counter)
        (find mug) (find kitchen_counter) (find sofa_table)
        (at mug) (at kitchen_counter) (detected mug)
        (graspable mug) (reachable mug)
        (placeable sofa_table) (reachable sofa_table)
    )
    (:goal (on mug sofa_table))
)
; the robot is at the mug and sees it, so the next action is (grasp mug)
"""

STEP = '''Start working. Continue from the situation below.

The instruction:
"""
{instruction}
"""

The last action and its outcome:
"""
{last}
"""

The current problem:
"""
{problem}"""

The next action is:'''


@dataclass(frozen=True)
class WorkedExample:
    """A (situation, next action) pair produced by the oracle on another task's state."""

    instruction: str
    problem: str
    action: str


def _examples_text(examples: Sequence[WorkedExample]) -> str:
    parts = ["Solved examples from other situations (same domain):"]
    for i, ex in enumerate(examples, 1):
        parts.append(
            f"Example {i}. Instruction: {ex.instruction}\n{ex.problem.strip()}\n"
            f"The next action is: {ex.action}"
        )
    return "\n\n".join(parts)


@dataclass(frozen=True)
class PlannerPrompt:
    """Builds the planner's chat. ``style='paper'`` keeps the paper's hand-shake turns
    ("wait for my input" / "Understood"); ``style='compact'`` puts role, domain and examples
    in one system message."""

    domain: Domain
    style: str = "compact"
    examples: tuple[WorkedExample, ...] = ()

    def static(self) -> tuple[Message, ...]:
        env = ENVIRONMENT.format(domain=write_domain(self.domain), example=EXAMPLE_PROBLEM)
        if self.examples:
            env += "\n\n" + _examples_text(self.examples)
        if self.style == "paper":
            return (
                Message(
                    "user",
                    ROLE + ' Do not start until I say "Start working"; until then reply '
                    '"Waiting for the next input."',
                ),
                Message("assistant", "Understood. Waiting for the next input."),
                Message("user", env + "\n\nDo not start working yet."),
                Message("assistant", "Understood. Waiting for the next input."),
            )
        return (Message("system", ROLE + "\n\n" + env),)

    def step(self, instruction: str, last: str, problem: str) -> tuple[Message, ...]:
        text = STEP.format(instruction=instruction, last=last or "none yet", problem=problem)
        return (*self.static(), Message("user", text))


def feedback_message(rejected: Sequence[tuple[str, str]]) -> str:
    """The re-ask after the gate rejected every candidate: each one with why."""
    lines = ["None of these actions can be done now:"]
    lines.extend(f"- {text}: {why}" for text, why in rejected)
    lines.append("Choose a different action that is possible in :init. The next action is:")
    return "\n".join(lines)
