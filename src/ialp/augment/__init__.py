"""Instruction augmentation: the instruction and the robot's observations become the planning
context (a PDDL problem whose ``:init`` is the believed current state, and the goal).

Public API: :class:`Augmenter` and :class:`AugmentConfig`, the :class:`PlanningContext` it
produces, the predicate plugin contract (:class:`Predicate`, :class:`PredicateContext`) and the
registry :data:`PREDICATES`. The submodules (``objects``, ``checks``, ``goal``, ``promptable``,
``embed``) hold the individual prompts and matchers.
"""

from ialp.augment.augmenter import AugmentConfig, Augmented, Augmenter
from ialp.augment.context import PlanningContext
from ialp.augment.plugin import Predicate, PredicateContext
from ialp.augment.predicates import PREDICATES, PerceptPredicate

__all__ = [
    "PREDICATES",
    "AugmentConfig",
    "Augmented",
    "Augmenter",
    "PerceptPredicate",
    "PlanningContext",
    "Predicate",
    "PredicateContext",
]
