"""The LLM layer: one backend protocol, an embedded llama.cpp backend, an OpenAI-compatible
backend, and a scripted test double.

Importing this package loads neither llama.cpp nor the openai client: each backend imports
its runtime when it is made.

>>> from ialp.llm import make_backend, Message
>>> llm = make_backend("scripted", replies=[["(move robot hall)", "(scan robot)"]])
>>> [c.text for c in llm.generate((Message("user", "next action?"),), n=2)]
['(move robot hall)', '(scan robot)']

The built-in backends (``BACKENDS``):

* ``llama-cpp`` (default): a GGUF model from a PyPI package, in-process, offline;
* ``openai``: any OpenAI-compatible endpoint (OpenAI, vLLM, Ollama, ``llama_cpp.server``);
* ``scripted``: a test double for unit tests, never a default.
"""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path
from typing import Any

from ialp.llm.base import Backend
from ialp.llm.config import DEFAULT_BACKEND, ENV_PREFIX, ResolvedConfig, resolve_config
from ialp.llm.models import MODELS, ModelSource
from ialp.llm.options import LlamaCppOptions, OpenAIOptions
from ialp.llm.types import (
    BackendStats,
    Completion,
    IncompleteCompletion,
    Message,
    Prompt,
    Scored,
    TokenLogprob,
    Usage,
    require_complete,
)
from ialp.registry import Registry

__all__ = [
    "BACKENDS",
    "DEFAULT_BACKEND",
    "ENV_PREFIX",
    "MODELS",
    "Backend",
    "BackendStats",
    "Completion",
    "IncompleteCompletion",
    "LlamaCppOptions",
    "Message",
    "ModelSource",
    "OpenAIOptions",
    "Prompt",
    "ResolvedConfig",
    "Scored",
    "TokenLogprob",
    "Usage",
    "make_backend",
    "require_complete",
    "resolve_backend_config",
]

BACKENDS: Registry[Backend] = Registry("LLM backend")


def _llama_cpp(**options: Any) -> Backend:
    from ialp.llm.llamacpp import LlamaCppBackend

    return LlamaCppBackend(LlamaCppOptions(**options))


def _openai(**options: Any) -> Backend:
    from ialp.llm.openai_compat import OpenAIBackend

    return OpenAIBackend(OpenAIOptions(**options))


def _scripted(**options: Any) -> Backend:
    from ialp.llm.scripted import ScriptedBackend

    return ScriptedBackend(**options)


BACKENDS.register(
    "llama-cpp",
    _llama_cpp,
    summary="embedded llama.cpp running a GGUF model from a PyPI package (offline, CPU)",
    defaults=asdict(LlamaCppOptions()),
    tags=("embedded", "logprobs", "score", "grammar"),
)
BACKENDS.register(
    "openai",
    _openai,
    summary="OpenAI-compatible HTTP endpoint (OpenAI, vLLM, Ollama, llama_cpp.server)",
    defaults=asdict(OpenAIOptions()),
    tags=("remote", "logprobs"),
)
BACKENDS.register(
    "scripted",
    _scripted,
    summary="TEST DOUBLE: replays scripted replies with made-up log-probabilities (unit tests)",
    defaults={"replies": (), "logprobs": None, "model": "script", "latency_s": 0.0},
    tags=("test-double",),
)


def resolve_backend_config(
    name: str | None = None,
    *,
    config_file: Path | str | None = None,
    environ: dict[str, str] | None = None,
    **overrides: Any,
) -> ResolvedConfig:
    """The backend and options :func:`make_backend` would use, with where each came from."""
    return resolve_config(
        BACKENDS, name, config_file=config_file, overrides=overrides, environ=environ
    )


def make_backend(
    name: str | None = None,
    *,
    config_file: Path | str | None = None,
    environ: dict[str, str] | None = None,
    **overrides: Any,
) -> Backend:
    """Make a backend from flags (``name``, ``overrides``) > ``config_file`` > ``IALP_LLM_*``.

    The default backend is ``llama-cpp`` with its default model. Unknown backends or options
    raise :class:`~ialp.errors.UnknownNameError` / :class:`~ialp.errors.ConfigError` with a
    "did you mean"; a backend whose runtime or model package is missing raises
    :class:`~ialp.errors.BackendUnavailable` naming the pip command.
    """
    resolved = resolve_backend_config(name, config_file=config_file, environ=environ, **overrides)
    return BACKENDS.make(resolved.backend, **resolved.options)
