"""Backend configuration: flags, a TOML file and ``IALP_LLM_*`` environment variables.

Precedence, highest first: flags (keyword overrides), the config file, the environment, the
backend's own defaults. Every key is checked:

* a key that no registered backend accepts is an error with a "did you mean" hint, wherever
  it comes from;
* a flag that the chosen backend does not accept is an error (it was asked for explicitly);
* a key from the file or the environment that only *another* backend accepts is skipped (so a
  config can hold settings for several backends), and the skip is logged.

The file is TOML; its ``[llm]`` table holds the keys (a file made only of top-level keys is
read as that table). The environment holds ``IALP_LLM_<KEY>`` (upper case), e.g.
``IALP_LLM_BACKEND=openai``, ``IALP_LLM_BASE_URL=http://127.0.0.1:8000/v1``;
``IALP_LLM_CONFIG`` names a config file to read when none is passed.

Values from the environment are strings; they are converted to the type of the key's default
(bool: ``1/true/yes/on`` or ``0/false/no/off``; tuples: comma-separated).
"""

from __future__ import annotations

import logging
import os
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ialp.errors import ConfigError, did_you_mean
from ialp.registry import Registry

__all__ = ["DEFAULT_BACKEND", "ENV_PREFIX", "ResolvedConfig", "convert_value", "resolve_config"]

log = logging.getLogger(__name__)

ENV_PREFIX = "IALP_LLM_"
DEFAULT_BACKEND = "llama-cpp"
_CONFIG_ENV = ENV_PREFIX + "CONFIG"
_TRUE = {"1", "true", "yes", "on"}
_FALSE = {"0", "false", "no", "off"}


@dataclass(frozen=True)
class ResolvedConfig:
    """The chosen backend, its options, and where each option came from."""

    backend: str
    options: dict[str, Any] = field(default_factory=dict)
    sources: dict[str, str] = field(default_factory=dict)


def convert_value(key: str, value: Any, default: Any, source: str) -> Any:
    """Convert ``value`` to the type of ``default`` (strings from the environment mainly)."""
    if default is None or value is None:
        return value
    try:
        if isinstance(default, bool):
            if isinstance(value, bool):
                return value
            if isinstance(value, str) and value.strip().lower() in _TRUE | _FALSE:
                return value.strip().lower() in _TRUE
            raise ValueError("expected true/false")
        if isinstance(default, int):
            if isinstance(value, bool):
                raise ValueError("expected an integer")
            if isinstance(value, float) and not value.is_integer():
                raise ValueError("expected an integer")
            return int(value)
        if isinstance(default, float):
            if isinstance(value, bool):
                raise ValueError("expected a number")
            return float(value)
        if isinstance(default, tuple):
            if isinstance(value, str):
                return tuple(v.strip() for v in value.split(",") if v.strip())
            if isinstance(value, list | tuple):
                return tuple(value)
            raise ValueError("expected a list")
        if isinstance(default, str):
            if not isinstance(value, str):
                raise ValueError("expected a string")
            return value
    except (TypeError, ValueError) as e:
        raise ConfigError(
            f"option {key!r} from {source}: cannot use {value!r} ({e}); the default is {default!r}"
        ) from None
    return value


_convert = convert_value


def _read_file(path: Path) -> dict[str, Any]:
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ConfigError(f"LLM config file {str(path)!r} does not exist") from None
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"LLM config file {str(path)!r} is not valid TOML: {e}") from None
    if "llm" in data:
        table = data["llm"]
        if not isinstance(table, dict):
            raise ConfigError(f"{str(path)!r}: 'llm' must be a table ([llm])")
        return dict(table)
    if any(isinstance(v, dict) for v in data.values()):
        log.debug("%s has no [llm] table; it sets no LLM option", path)
        return {}
    return dict(data)


def _read_env(environ: Mapping[str, str]) -> dict[str, str]:
    out = {}
    for name, value in environ.items():
        if name.startswith(ENV_PREFIX) and name != _CONFIG_ENV:
            out[name[len(ENV_PREFIX) :].lower()] = value
    return out


def resolve_config(
    registry: Registry[Any],
    name: str | None = None,
    *,
    config_file: Path | str | None = None,
    overrides: Mapping[str, Any] | None = None,
    environ: Mapping[str, str] | None = None,
) -> ResolvedConfig:
    """Merge flags (``name``, ``overrides``), file and environment for ``registry``'s backends.

    ``environ`` defaults to ``os.environ``. See the module documentation for the rules.
    """
    env_all = os.environ if environ is None else environ
    flags = dict(overrides or {})
    if "backend" in flags:
        if name is not None and flags["backend"] != name:
            raise ConfigError(f"backend given twice: {name!r} and backend={flags['backend']!r}")
        name = flags.pop("backend")
    if config_file is None and env_all.get(_CONFIG_ENV):
        config_file = env_all[_CONFIG_ENV]
    file_opts = _read_file(Path(config_file)) if config_file is not None else {}
    env_opts = _read_env(env_all)

    known: dict[str, set[str]] = {}
    for spec in registry:
        for key in spec.defaults:
            known.setdefault(key, set()).add(spec.name)
    accepted_anywhere = set(known) | {"backend"}

    def where(source: str, key: str) -> str:
        if source == "env":
            return f"environment variable {ENV_PREFIX}{key.upper()}"
        if source == "file":
            return f"config file {str(config_file)!r}"
        return "flags"

    for source, opts in (("file", file_opts), ("env", env_opts)):
        for key in opts:
            if key not in accepted_anywhere:
                raise ConfigError(
                    f"unknown LLM option {key!r} in {where(source, key)}"
                    f"{did_you_mean(key, accepted_anywhere)}"
                )

    backend: str
    if name is not None:
        backend, backend_source = name, "flags"
    elif "backend" in file_opts:
        backend, backend_source = file_opts["backend"], "file"
    elif "backend" in env_opts:
        backend, backend_source = env_opts["backend"], "env"
    else:
        backend, backend_source = DEFAULT_BACKEND, "default"
    if not isinstance(backend, str):
        raise ConfigError(f"LLM backend must be a name, got {backend!r}")
    spec = registry.spec(backend)  # UnknownNameError with did-you-mean
    accepted = set(spec.defaults)

    for key in flags:
        if key not in accepted:
            others = sorted(known.get(key, ()))
            hint = (
                f" (it is an option of {', '.join(others)})"
                if others
                else did_you_mean(key, accepted | {"backend"})
            )
            raise ConfigError(
                f"LLM backend {backend!r} has no option {key!r}{hint}; "
                f"its options: {', '.join(sorted(accepted)) or 'none'}"
            )

    options: dict[str, Any] = {}
    sources: dict[str, str] = {"backend": backend_source}
    for source, opts in (("env", env_opts), ("file", file_opts), ("flags", flags)):
        for key, value in opts.items():
            if key == "backend":
                continue
            if key not in accepted:
                log.debug(
                    "LLM option %r from %s is not used by backend %r",
                    key,
                    where(source, key),
                    backend,
                )
                continue
            options[key] = _convert(key, value, spec.defaults[key], where(source, key))
            sources[key] = source
    return ResolvedConfig(backend, options, sources)
