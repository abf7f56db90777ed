"""Options of the built-in backends, as frozen dataclasses.

Kept apart from the backends so that listing or checking options imports no runtime.
Every field can be set by a flag, the config file or an ``IALP_LLM_<FIELD>`` variable.
"""

from __future__ import annotations

from dataclasses import dataclass
from urllib.parse import urlparse

from ialp.errors import ConfigError
from ialp.llm.models import MODELS
from ialp.llm.retry import RetryPolicy

__all__ = ["CHAT_TEMPLATES", "OPENAI_URL", "LlamaCppOptions", "OpenAIOptions"]

CHAT_TEMPLATES = ("auto", "model", "plain")
OPENAI_URL = "https://api.openai.com/v1"


@dataclass(frozen=True)
class LlamaCppOptions:
    """Options of the ``llama-cpp`` backend (all settable by flag, file or ``IALP_LLM_*``).

    ``model`` names a registered model (:data:`ialp.llm.models.MODELS`); ``model_path`` (a
    GGUF file) replaces it. ``parallel`` bounds how many sequences are decoded together
    (samples of one call, or continuations of one scoring batch). ``batch_multiple`` pads
    every decoded batch to a multiple of it (0: the model's own value, 8 for a GGUF file).
    ``exact=True`` samples and scores one sequence at a time (slower, bit-reproducible; see
    :mod:`ialp.llm.llamacpp`). ``passive_wait`` sets ``OMP_WAIT_POLICY=PASSIVE`` (unless it is
    set already) before llama.cpp is first imported: spinning OpenMP threads make llama.cpp
    10-30x slower when other processes share the cores, at ~10% cost on an idle machine.
    """

    model: str = "smollm2-135m"
    model_path: str = ""
    chat_template: str = "auto"
    n_ctx: int = 4096
    n_threads: int = 2
    n_batch: int = 512
    parallel: int = 24
    batch_multiple: int = 0
    exact: bool = False
    passive_wait: bool = True
    seed: int = 0
    cache_dir: str = ""
    verbose: bool = False

    def __post_init__(self) -> None:
        if not self.model_path and self.model not in MODELS:
            MODELS.spec(self.model)  # UnknownNameError with did-you-mean
        if self.chat_template not in CHAT_TEMPLATES:
            raise ConfigError(
                f"llama-cpp backend: chat_template must be one of {', '.join(CHAT_TEMPLATES)}, "
                f"got {self.chat_template!r}"
            )
        for key, low in (("n_ctx", 256), ("n_threads", 1), ("n_batch", 32), ("parallel", 1)):
            value = getattr(self, key)
            if not isinstance(value, int) or value < low:
                raise ConfigError(
                    f"llama-cpp backend: {key} must be an integer >= {low}, got {value!r}"
                )
        if not isinstance(self.batch_multiple, int) or not 0 <= self.batch_multiple <= 64:
            raise ConfigError(
                f"llama-cpp backend: batch_multiple must be in 0..64, got {self.batch_multiple!r}"
            )
        if self.parallel > 64:
            raise ConfigError(f"llama-cpp backend: parallel must be <= 64, got {self.parallel}")


@dataclass(frozen=True)
class OpenAIOptions:
    """Options of the ``openai`` backend (all settable by flag, file or ``IALP_LLM_*``)."""

    model: str = "gpt-4o"
    base_url: str = OPENAI_URL
    api_key_env: str = "OPENAI_API_KEY"
    timeout_s: float = 60.0
    max_retries: int = 3
    retry_base_s: float = 0.5
    retry_max_s: float = 8.0
    top_logprobs: int = 0
    seed: int = 0
    require_logprobs: bool = True
    grammar_field: str = ""

    def __post_init__(self) -> None:
        if not self.model:
            raise ConfigError("openai backend: model must be a non-empty name")
        parsed = urlparse(self.base_url)
        if parsed.scheme not in ("http", "https") or not parsed.netloc:
            raise ConfigError(
                f"openai backend: base_url must be an http(s) URL such as "
                f"http://127.0.0.1:8000/v1, got {self.base_url!r}"
            )
        if not self.api_key_env or not self.api_key_env.replace("_", "").isalnum():
            raise ConfigError(
                f"openai backend: api_key_env names an environment variable, "
                f"got {self.api_key_env!r}"
            )
        if self.timeout_s <= 0:
            raise ConfigError(f"openai backend: timeout_s must be > 0, got {self.timeout_s!r}")
        if not 0 <= self.top_logprobs <= 20:
            raise ConfigError(
                f"openai backend: top_logprobs must be in 0..20, got {self.top_logprobs!r}"
            )
        RetryPolicy(self.max_retries, self.retry_base_s, 2.0, self.retry_max_s)

    @property
    def retry(self) -> RetryPolicy:
        return RetryPolicy(self.max_retries, self.retry_base_s, 2.0, self.retry_max_s)
