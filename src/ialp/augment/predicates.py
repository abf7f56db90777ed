"""The predicate library: every predicate of the problem is answered by a plugin.

Promptable and grounding predicates share one contract, :class:`Predicate`:
``evaluate(observation, args, context) -> Fact``. ialp registers one plugin per predicate of
the room domain in :data:`PREDICATES`; a user adds a predicate (a new perception mechanism, a
new prompt) by registering a plugin under the predicate's name. The augmenter looks plugins up
by predicate name, so a domain with new predicates only needs new plugins, not a new core.
"""

from __future__ import annotations

from dataclasses import dataclass

from ialp.augment.plugin import Kind, Predicate, PredicateContext
from ialp.augment.promptable import RelationPredicate, SensedOrVisionPredicate
from ialp.facts import Fact
from ialp.observation import Observation
from ialp.pddl.logic import Atom
from ialp.registry import Registry

__all__ = [
    "PREDICATES",
    "PerceptPredicate",
    "Predicate",
    "PredicateContext",
]


@dataclass(frozen=True)
class PerceptPredicate:
    """A predicate read from the robot's perception outputs (``Observation.percepts``).

    The world's perception stack computes these (a voxel map and A* for ``find``, a segmenter
    for ``detected``, a grasp sampler for ``graspable``...); this plugin turns the latest
    percept into a fact with its evidence. With no percept the value is False (closed world)
    and the evidence says that nothing was perceived.

    A percept whose evidence says ``observed: False`` is perception admitting it could not
    look (the object was never in view: a pill box in a shut drawer has no place in the map).
    When the robot's own actions predict the atom true (``context.predicted``: ``move drawer``
    brings the robot to what it believes is in the drawer), that prediction stands, with
    source ``belief`` and the percept kept as evidence; otherwise the percept's value does.
    """

    name: str
    kind: Kind = "grounding"
    source_prefix: str = "perception"

    def evaluate(
        self, observation: Observation, args: tuple[str, ...], context: PredicateContext
    ) -> Fact:
        p = observation.percept(self.name, args)
        atom = Atom(self.name, args)
        if p is None:
            return Fact(atom, False, f"{self.source_prefix}:none", {"note": "no percept"})
        evidence = {"mechanism": p.mechanism, **dict(p.evidence)}
        by = context.predicted.get(atom)
        if not p.value and by is not None and p.evidence.get("observed") is False:
            kept = {"predicted_by": by, "perception": {"source": p.source, **evidence}}
            return Fact(atom, True, "belief", kept, 0.5)
        # a stand-in computed from a simulator's state keeps saying so, all the way to the trace
        source = p.source if p.source.startswith("privileged:") else None
        source = source or f"{self.source_prefix}:{p.mechanism}"
        return Fact(atom, p.value, source, evidence, p.confidence)


PREDICATES: Registry[Predicate] = Registry("predicate")


def _relation(name: str) -> Predicate:
    return RelationPredicate(name)  # type: ignore[return-value]


def _sensed(name: str) -> Predicate:
    return SensedOrVisionPredicate(name)  # type: ignore[return-value]


for _name in ("on", "in"):
    PREDICATES.register(
        _name,
        _relation,
        summary=f"promptable predicate {_name}, answered by the LLM from the instruction",
        defaults={"name": _name},
        tags=("promptable",),
    )
for _name in ("holding", "opened"):
    PREDICATES.register(
        _name,
        _sensed,
        summary=f"promptable predicate {_name}: a VLM on the camera image, else the robot's sensor",
        defaults={"name": _name},
        tags=("promptable",),
    )
for _name in ("at", "find", "detected", "graspable", "reachable", "placeable"):
    PREDICATES.register(
        _name,
        PerceptPredicate,
        summary=f"grounding predicate {_name}, read from the robot's perception outputs",
        defaults={"name": _name},
        tags=("grounding",),
    )
