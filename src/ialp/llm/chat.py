"""Rendering a chat into the text an embedded model reads.

Two renderers, one contract: ``render(chat)`` is the chat with an assistant turn opened, so
that the model's next token is the first token of the reply; ``end_text`` is the text that
closes an assistant turn (its first token is the end-of-turn token when the template has one);
``stops`` are strings that, when generated, end the reply.

* :class:`JinjaChatTemplate` runs the model's own chat template (from the GGUF metadata,
  e.g. SmolLM2's ChatML ``<|im_start|>assistant\\n``).
* :class:`PlainChatTemplate` is for base models without a template (Gemma 3 270M): each turn
  is ``"<Role>:\\n<content>\\n\\n"`` and the open assistant turn is ``"Assistant:\\n"``. A
  reply ends at a blank line (``end_text = "\\n\\n"``), or where the model starts a new turn.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

from ialp.errors import BackendError, ConfigError
from ialp.llm.types import Message

__all__ = ["ChatTemplate", "JinjaChatTemplate", "PlainChatTemplate"]


class ChatTemplate(Protocol):
    name: str
    end_text: str
    stops: tuple[str, ...]

    def render(self, chat: Sequence[Message]) -> str: ...


_LABELS = {"system": "System", "user": "User", "assistant": "Assistant"}


@dataclass(frozen=True)
class PlainChatTemplate:
    """A plain-text transcript for base models (see the module documentation)."""

    name: str = "plain"
    end_text: str = "\n\n"
    stops: tuple[str, ...] = ("\n\n", "\nUser:", "\nSystem:", "\nAssistant:")

    def render(self, chat: Sequence[Message]) -> str:
        parts = [f"{_LABELS[m.role]}:\n{m.content.strip()}{self.end_text}" for m in chat]
        parts.append(f"{_LABELS['assistant']}:\n")
        return "".join(parts)


class JinjaChatTemplate:
    """A model's own Jinja chat template, rendered with ``add_generation_prompt=True``."""

    name = "model"

    def __init__(self, source: str, *, bos_token: str = "", eos_token: str = "") -> None:
        try:
            import jinja2
            from jinja2.sandbox import ImmutableSandboxedEnvironment
        except ImportError:  # pragma: no cover - jinja2 comes with llama-cpp-python
            raise BackendError("rendering a model's chat template needs jinja2") from None
        env = ImmutableSandboxedEnvironment(
            trim_blocks=True, lstrip_blocks=True, undefined=jinja2.StrictUndefined
        )

        def raise_exception(message: str) -> None:
            raise ConfigError(f"the model's chat template refused the chat: {message}")

        env.globals["raise_exception"] = raise_exception
        try:
            self._template = env.from_string(source)
        except jinja2.TemplateError as e:
            raise BackendError(f"the model's chat template does not parse: {e}") from None
        self._jinja = jinja2
        self.bos_token = bos_token
        self.eos_token = eos_token
        self.end_text = self._derive_end_text()
        self.stops = ()

    def _render(self, chat: Sequence[Message], add_generation_prompt: bool) -> str:
        messages = [{"role": m.role, "content": m.content} for m in chat]
        try:
            text = self._template.render(
                messages=messages,
                add_generation_prompt=add_generation_prompt,
                bos_token=self.bos_token,
                eos_token=self.eos_token,
            )
        except self._jinja.TemplateError as e:
            raise BackendError(f"the model's chat template failed on this chat: {e}") from None
        # the tokenizer adds BOS itself where the model wants one
        if self.bos_token and text.startswith(self.bos_token):
            text = text[len(self.bos_token) :]
        return text

    def render(self, chat: Sequence[Message]) -> str:
        return self._render(chat, add_generation_prompt=True)

    def _derive_end_text(self) -> str:
        """What the template writes after an assistant reply, e.g. ``<|im_end|>``."""
        marker = "\u2063IALP\u2063"
        probe = (Message("user", "hi"), Message("assistant", marker))
        text = self._render(probe, add_generation_prompt=False)
        at = text.rfind(marker)
        if at < 0:
            raise BackendError("the model's chat template drops assistant messages")
        return text[at + len(marker) :].rstrip() or "\n"
