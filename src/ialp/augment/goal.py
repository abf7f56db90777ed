"""The goal of the PDDL problem, found from the instruction — two ways, one module each:

* :mod:`ialp.augment.goal_generate` — the paper's: the LLM writes the goal (optionally under a
  grammar of the domain's atoms), checked by the parser and re-asked with its error;
* :mod:`ialp.augment.goal_score` — for small models: candidate goals scored (``score``) or read
  as English and ranked by what the instruction adds (``score-pmi``);
* :mod:`ialp.augment.reading` — the default (``read``): the instruction read with the domain's
  phrases, the goal chosen in the goal space of the domain's literals.

This module names the methods and re-exports both APIs.
"""

from __future__ import annotations

from ialp.augment.goal_generate import (
    GOAL_EXAMPLE,
    GoalAttempt,
    GoalGeneration,
    gbnf_literal,
    generate_goal,
    goal_grammar,
    goal_prompt,
    predicate_lines,
)
from ialp.augment.goal_score import (
    PREDICATE_GLOSSES,
    GoalSelection,
    achievable_atoms,
    gloss_goal,
    gloss_prompt,
    goal_candidates,
    select_goal,
)

__all__ = [
    "GOAL_EXAMPLE",
    "GOAL_METHODS",
    "PREDICATE_GLOSSES",
    "GoalAttempt",
    "GoalGeneration",
    "GoalSelection",
    "achievable_atoms",
    "gbnf_literal",
    "generate_goal",
    "gloss_goal",
    "gloss_prompt",
    "goal_candidates",
    "goal_grammar",
    "goal_prompt",
    "predicate_lines",
    "select_goal",
]

#: How the goal is chosen: ``generate`` (the paper: the LLM writes it), ``score`` (candidate
#: goals in PDDL scored after the goal prompt, best mean token log-probability) and
#: ``score-pmi`` (candidate goals read as English sentences, best pointwise mutual information
#: with the instruction).
#: ``read`` (the default: the instruction read with the domain's phrases,
#: :mod:`ialp.augment.reading`; ``score-pmi`` when the phrases find no request).
GOAL_METHODS = ("read", "generate", "score", "score-pmi")
