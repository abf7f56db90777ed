"""Run settings: every knob of a run, built in one place from flags, a TOML file and the
environment (highest first), with one dataclass per layer.

* ``[planner]`` → :class:`~ialp.planner.PlannerConfig` (``preset`` picks the base: ``default``
  or ``paper``; every other key a field of it), environment ``IALP_PLANNER_<KEY>``;
* ``[augment]`` → :class:`~ialp.augment.AugmentConfig`, ``IALP_AUGMENT_<KEY>``;
* ``[agent]`` → :class:`AgentConfig` (the episode's guards and step limit), ``IALP_AGENT_<KEY>``;
* ``[world]`` → the world's registry name (``name``) and its own ``options`` table,
  ``IALP_WORLD_NAME``;
* ``[llm]`` → the LLM backend (read by :mod:`ialp.llm.config`, same file).

Rules: an unknown key is an error with "did you mean"; a key that has no effect under the
chosen settings is an error that says why (``k`` with exhaustive selection, LLM settings with
a planner that chooses without one); the paper's preset finds the goal the paper's way
(``generate``) unless the goal method is given. :attr:`RunSettings.sources` says where each
explicit value came from.
"""

from __future__ import annotations

import os
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

from ialp.augment import AugmentConfig
from ialp.errors import ConfigError, did_you_mean
from ialp.llm.config import convert_value
from ialp.planner import NULL_VARIANTS, PRESETS, PlannerConfig, planner_config

__all__ = ["SECTIONS", "AgentConfig", "RunSettings", "resolve_run"]

SECTIONS = ("planner", "augment", "agent", "world")
ENV_PREFIX = "IALP_"

#: Planner fields that only act when an LLM chooses, and those that only act when it samples.
_LLM_FIELDS = (
    "k",
    "selection",
    "constrained",
    "examples",
    "score",
    "max_rounds",
    "temperature",
    "max_tokens",
    "style",
    "progress_weight",
)
_SAMPLING_FIELDS = ("k", "constrained", "max_rounds", "temperature", "max_tokens")


@dataclass(frozen=True)
class AgentConfig:
    """The episode's own settings: ``max_failures`` failures in a row make an action refused
    until another succeeds; ``avoid_cycles`` refuses an action already done from the same
    believed state; ``max_steps`` ends the episode."""

    max_failures: int = 2
    avoid_cycles: bool = True
    max_steps: int = 25

    def __post_init__(self) -> None:
        if self.max_failures < 1 or self.max_steps < 1:
            raise ConfigError("max_failures and max_steps must be >= 1")


@dataclass(frozen=True)
class RunSettings:
    planner: PlannerConfig
    augment: AugmentConfig
    agent: AgentConfig
    world: str = "symbolic"
    world_options: dict[str, Any] = field(default_factory=dict)
    sources: dict[str, str] = field(default_factory=dict)


def _fields(cls: type) -> dict[str, Any]:
    return {f.name: f.default for f in fields(cls)}


_KEYS: dict[str, dict[str, Any]] = {
    "planner": {"preset": "default", **_fields(PlannerConfig)},
    "augment": _fields(AugmentConfig),
    "agent": _fields(AgentConfig),
    "world": {"name": "symbolic", "options": {}},
}


def _read_file(path: Path) -> dict[str, dict[str, Any]]:
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ConfigError(f"config file {str(path)!r} does not exist") from None
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"config file {str(path)!r} is not valid TOML: {e}") from None
    out: dict[str, dict[str, Any]] = {}
    for section, table in data.items():
        if section == "llm":
            continue  # the LLM layer reads it
        if section not in SECTIONS:
            raise ConfigError(
                f"{path}: unknown section [{section}]{did_you_mean(section, (*SECTIONS, 'llm'))}"
                f"; accepted: {', '.join((*SECTIONS, 'llm'))}"
            )
        if not isinstance(table, dict):
            raise ConfigError(f"{path}: [{section}] must be a table")
        out[section] = dict(table)
    return out


def _read_env(environ: Mapping[str, str]) -> dict[str, dict[str, Any]]:
    out: dict[str, dict[str, Any]] = {}
    for name, value in environ.items():
        for section in SECTIONS:
            prefix = f"{ENV_PREFIX}{section.upper()}_"
            if name.startswith(prefix):
                key = name[len(prefix) :].lower()
                if section == "world" and key != "name":
                    continue  # world options come from the file or flags
                out.setdefault(section, {})[key] = value
    return out


def resolve_run(
    flags: Mapping[str, Mapping[str, Any]] | None = None,
    *,
    config_file: str | Path | None = None,
    environ: Mapping[str, str] | None = None,
) -> RunSettings:
    """Merge ``flags`` (``{"planner": {"k": 4}, ...}``: explicitly given values only), the
    config file and the environment into :class:`RunSettings` (see the module docstring)."""
    env = os.environ if environ is None else environ
    layers = [
        ("environment", _read_env(env)),
        (f"config file {str(config_file)!r}", _read_file(Path(config_file)) if config_file else {}),
        ("flags", {k: dict(v) for k, v in (flags or {}).items()}),
    ]
    merged: dict[str, dict[str, Any]] = {s: {} for s in SECTIONS}
    sources: dict[str, str] = {}
    for where, layer in layers:
        for section, values in layer.items():
            if section not in SECTIONS:
                raise ConfigError(f"unknown settings section {section!r} in {where}")
            known = _KEYS[section]
            for key, value in values.items():
                if key not in known:
                    what = (
                        f"environment variable {ENV_PREFIX}{section.upper()}_{key.upper()}"
                        if where == "environment"
                        else f"{key!r} in {where}"
                    )
                    raise ConfigError(
                        f"unknown {section} setting {what}{did_you_mean(key, known)} "
                        f"(accepted: {', '.join(known)})"
                    )
                default = known[key]
                label = f"{section}.{key} from {where}"
                if where == "environment" and key != "options":
                    typed = {"goal_not_done": True}.get(key, default)
                    if typed is not None:
                        value = convert_value(label, value, typed, where)
                merged[section][key] = value
                sources[f"{section}.{key}"] = where
    # --- planner ---
    p = dict(merged["planner"])
    preset = p.pop("preset", "default")
    if preset not in PRESETS:
        from ialp.errors import UnknownNameError

        raise UnknownNameError("planner preset", preset, PRESETS)
    planner = planner_config(preset, **p)
    _check_effect(planner, set(p), sources)
    # --- augment: the paper's preset finds the goal the paper's way unless told otherwise ---
    a = dict(merged["augment"])
    if preset == "paper" and "goal" not in a and not a.get("faithful"):
        a["goal"] = "generate"
    if "seed" not in a:
        a["seed"] = planner.seed
    augment = AugmentConfig(**a)
    if augment.goal == "generate" and "glosses" in a:
        raise ConfigError(
            "augment.glosses has no effect with goal generate (the glosses are read by "
            "score-pmi only)"
        )
    agent = AgentConfig(**merged["agent"])
    w = merged["world"]
    options = w.get("options", {})
    if not isinstance(options, Mapping):
        raise ConfigError("world options must be a table of KEY = VALUE")
    return RunSettings(planner, augment, agent, w.get("name", "symbolic"), dict(options), sources)


def _check_effect(cfg: PlannerConfig, given: set[str], sources: Mapping[str, str]) -> None:
    """Refuse a planner setting that would change nothing under the chosen ones."""

    def where(key: str) -> str:
        return sources.get(f"planner.{key}", "the preset")

    if cfg.variant in NULL_VARIANTS:
        idle = [k for k in _LLM_FIELDS if k in given]
        if idle:
            raise ConfigError(
                f"{', '.join(idle)} (from {where(idle[0])}) has no effect: the {cfg.variant} "
                "planner chooses without an LLM (the LLM still finds the goal and the relations)"
            )
        return
    if cfg.selection == "exhaustive":
        idle = [k for k in _SAMPLING_FIELDS if k in given]
        if idle:
            raise ConfigError(
                f"{', '.join(idle)} (from {where(idle[0])}) has no effect with selection "
                "exhaustive: every gate-passing action is scored, nothing is sampled "
                "(use selection sample)"
            )
    if cfg.score != "saycan" and "progress_weight" in given:
        raise ConfigError("progress_weight has no effect unless score is saycan")
    if cfg.variant == "no-feasibility":
        idle = [k for k in ("stop_needs_goal", "reject_noop") if k in given]
        if idle:
            raise ConfigError(
                f"{', '.join(idle)} has no effect with no-feasibility: the gate checks nothing"
            )


def with_seed(settings: RunSettings, seed: int) -> RunSettings:
    """The same settings for another seed (planner sampling and augmentation)."""
    return replace(
        settings,
        planner=replace(settings.planner, seed=seed),
        augment=replace(settings.augment, seed=seed),
    )
