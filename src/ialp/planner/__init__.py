"""The planner: candidate actions scored by an LLM (or chosen by a baseline) behind the
feasibility gate, and :class:`IALPPlanner` with ``reset`` / ``get_action`` / ``update``.

Public API: :class:`IALPPlanner`, :class:`ActionSelector` (one decision from a
:class:`~ialp.augment.PlanningContext`), :class:`PlannerConfig` and its named
:data:`PRESETS` (:func:`planner_config`), the :class:`Decision` and :class:`Candidate` records,
and the :class:`FeasibilityGate`.
"""

from ialp.planner.agent import IALPPlanner
from ialp.planner.config import (
    NULL_VARIANTS,
    PRESETS,
    SCORES,
    SELECTIONS,
    VARIANTS,
    PlannerConfig,
    planner_config,
)
from ialp.planner.decision import Candidate, Decision
from ialp.planner.gate import FeasibilityGate, Verdict
from ialp.planner.selector import ActionSelector

__all__ = [
    "NULL_VARIANTS",
    "PRESETS",
    "SCORES",
    "SELECTIONS",
    "VARIANTS",
    "ActionSelector",
    "Candidate",
    "Decision",
    "FeasibilityGate",
    "IALPPlanner",
    "PlannerConfig",
    "Verdict",
    "planner_config",
]
