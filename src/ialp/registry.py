"""Explicit plugin registries (LLM backends, predicates, skills, scenes, tasks...).

A plugin is registered with a :class:`Spec` that names it, describes it and says how to
build it. Nothing registers itself as a side effect of being imported by accident: each
package that ships plugins calls :meth:`Registry.register` in one visible place, and a user
registers their own the same way. Looking up an unknown name fails with "did you mean".
"""

from __future__ import annotations

import importlib
import inspect
import re
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any, Generic, TypeVar

from ialp.errors import ConfigError, UnknownNameError

__all__ = ["Registry", "Spec"]

T = TypeVar("T")

_NAME = re.compile(r"^[a-z][a-z0-9_.:-]*$")


@dataclass(frozen=True)
class Spec(Generic[T]):
    """How to build one registered plugin.

    ``factory`` is a callable, or a ``"module:attribute"`` string imported only when the plugin
    is first made (a simulator's heavy dependencies are not loaded by ``ialp --help``)."""

    name: str
    factory: Callable[..., T] | str
    summary: str = ""
    defaults: dict[str, Any] = field(default_factory=dict)
    tags: tuple[str, ...] = ()

    def load(self) -> Callable[..., T]:
        """The factory itself (imported now if it was given as ``"module:attribute"``)."""
        if not isinstance(self.factory, str):
            return self.factory
        module, _, attr = self.factory.partition(":")
        try:
            return getattr(importlib.import_module(module), attr)  # type: ignore[no-any-return]
        except (ImportError, AttributeError) as e:
            raise ConfigError(f"cannot load {self.name!r} from {self.factory!r}: {e}") from e

    def make(self, **kwargs: Any) -> T:
        """Build the plugin: the spec's defaults overridden by ``kwargs``. An option the
        factory does not take is a clear error naming the ones it accepts."""
        factory = self.load()
        options = {**self.defaults, **kwargs}
        try:
            params = inspect.signature(factory).parameters
        except (TypeError, ValueError):  # pragma: no cover - builtins without a signature
            params = {}
        takes_any = any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values())
        if params and not takes_any:
            unknown = sorted(set(options) - set(params))
            if unknown:
                accepted = ", ".join(n for n in params if not n.startswith("_")) or "none"
                raise ConfigError(
                    f"{self.name}: unknown option(s) {', '.join(unknown)}; accepted: {accepted}"
                )
        return factory(**options)


class Registry(Generic[T]):
    """A named collection of :class:`Spec` of one kind of plugin."""

    def __init__(self, kind: str):
        self.kind = kind
        self._specs: dict[str, Spec[T]] = {}

    def register(
        self,
        name: str,
        factory: Callable[..., T] | str,
        *,
        summary: str = "",
        defaults: dict[str, Any] | None = None,
        tags: tuple[str, ...] = (),
        replace: bool = False,
    ) -> Spec[T]:
        """Register ``factory`` under ``name``; a second registration needs ``replace=True``."""
        if not _NAME.match(name):
            raise ConfigError(
                f"invalid {self.kind} name {name!r}: use lower-case letters, digits and _ . : -"
            )
        if name in self._specs and not replace:
            raise ConfigError(f"{self.kind} {name!r} is already registered (pass replace=True)")
        spec: Spec[T] = Spec(name, factory, summary, dict(defaults or {}), tags)
        self._specs[name] = spec
        return spec

    def unregister(self, name: str) -> None:
        self.spec(name)
        del self._specs[name]

    def spec(self, name: str) -> Spec[T]:
        try:
            return self._specs[name]
        except KeyError:
            raise UnknownNameError(self.kind, name, self._specs) from None

    def make(self, name: str, **kwargs: Any) -> T:
        return self.spec(name).make(**kwargs)

    def names(self) -> list[str]:
        return sorted(self._specs)

    def __contains__(self, name: object) -> bool:
        return name in self._specs

    def __iter__(self) -> Iterator[Spec[T]]:
        return iter(self._specs[n] for n in self.names())

    def __len__(self) -> int:
        return len(self._specs)
