"""How the planner decides: :class:`PlannerConfig` and its named :data:`PRESETS`."""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from ialp.errors import ConfigError, UnknownNameError

__all__ = [
    "NULL_VARIANTS",
    "PRESETS",
    "SCORES",
    "SELECTIONS",
    "VARIANTS",
    "PlannerConfig",
    "planner_config",
]

VARIANTS = (
    "ialp",
    "no-feasibility",
    "no-optimal-selection",
    "classical",
    "uniform",
    "heuristic",
)
#: Variants that choose without an LLM (baselines every LLM figure is read against).
NULL_VARIANTS = ("classical", "uniform", "heuristic")
SELECTIONS = ("sample", "exhaustive")
SCORES = ("logprob", "mean-logprob", "saycan")


@dataclass(frozen=True)
class PlannerConfig:
    """How the planner decides. See :data:`PRESETS` for the named combinations.

    * ``variant``: ``ialp`` (the paper's method), ``no-feasibility`` (grounding predicates
      removed from the problem), ``no-optimal-selection`` (first sample instead of argmax),
      ``classical`` (the oracle: an LLM+P-style baseline), and two nulls that use no LLM:
      ``uniform`` (a seeded uniform choice among the actions the gate lets through, ``alert``
      included) and ``heuristic`` (``stop`` when the gate offers it, else the gate-passing
      action with the lowest h_add after it, ties broken uniformly; ``alert`` when the goal
      is relaxed-unreachable);
    * ``selection``: ``sample`` K completions (the paper) or ``exhaustive``: score every action
      the gate lets through with ``Backend.score`` after the cached prefix;
    * ``constrained``: sample under a grammar of well-formed actions over the known objects;
    * ``examples``: number of in-context worked examples (oracle-made, from other tasks);
    * ``score``: ``logprob`` (sum, the paper), ``mean-logprob`` (length-normalised) or
      ``saycan`` (LLM probability × feasibility × goal progress, SayCan's product form:
      feasibility is the product of the confidences of the true facts the action's
      precondition mentions, 1.0 unless perception reports a confidence; progress is
      ``exp(-progress_weight × (h_add after the action − the best h_add among the
      candidates))``, so the LLM decides among the actions a classical heuristic ranks best).
    """

    variant: str = "ialp"
    k: int = 4
    selection: str = "sample"
    constrained: bool = False
    examples: int = 0
    score: str = "logprob"
    stop_needs_goal: bool = True
    reject_noop: bool = True
    max_rounds: int = 3
    temperature: float = 1.0
    max_tokens: int = 24
    style: str = "compact"
    seed: int = 0
    progress_weight: float = 3.0

    def __post_init__(self) -> None:
        if self.variant not in VARIANTS:
            raise UnknownNameError("planner variant", self.variant, VARIANTS)
        if self.selection not in SELECTIONS:
            raise UnknownNameError("selection", self.selection, SELECTIONS)
        if self.score not in SCORES:
            raise UnknownNameError("score", self.score, SCORES)
        if self.style not in ("compact", "paper"):
            raise UnknownNameError("prompt style", self.style, ("compact", "paper"))
        if self.k < 1 or self.max_rounds < 1 or self.max_tokens < 4:
            raise ConfigError("k and max_rounds must be >= 1 and max_tokens >= 4")
        if self.examples < 0:
            raise ConfigError("examples must be >= 0")

    def label(self) -> str:
        """A short label for tables: the variant and every option that differs from the paper."""
        parts = [self.variant]
        if self.variant == "classical":
            return "classical (oracle)"
        if self.variant == "uniform":
            return "uniform (random gate-passing action)"
        if self.variant == "heuristic":
            return "heuristic (h_add, no LLM)"
        if self.selection == "exhaustive":
            parts.append("exhaustive")
        elif self.k != 4:
            parts.append(f"K={self.k}")
        if self.constrained:
            parts.append("constrained")
        if self.examples:
            parts.append(f"{self.examples} examples")
        if self.score == "saycan":
            parts.append("saycan-product")
        elif self.score == "mean-logprob":
            parts.append("length-normalised")
        return " + ".join(parts)


#: Named planner configurations. ``paper`` is the method as published. ``default`` is the best
#: configuration measured against the null baselines with the embedded models (README,
#: "Figures"): none in which a 135M/270M model chooses the action beats the h_add heuristic, so
#: by default the heuristic chooses and the LLM supplies the goal and the relations. ``llm`` is
#: the best measured configuration in which the LLM chooses (exhaustive scoring of the
#: gate-passing actions, two worked examples, the SayCan-style product with goal progress).
PRESETS: dict[str, PlannerConfig] = {
    "paper": PlannerConfig(),
    "default": PlannerConfig(variant="heuristic"),
    "llm": PlannerConfig(selection="exhaustive", examples=2, score="saycan"),
}


def planner_config(preset: str = "default", **overrides: Any) -> PlannerConfig:
    if preset not in PRESETS:
        raise UnknownNameError("planner preset", preset, PRESETS)
    try:
        return replace(PRESETS[preset], **overrides)
    except TypeError as e:
        raise ConfigError(f"unknown planner option: {e}") from None
