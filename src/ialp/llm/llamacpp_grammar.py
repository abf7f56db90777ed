"""GBNF grammars for the embedded backend: one llama.cpp grammar sampler per sequence, with
the set of allowed next tokens memoised on (grammar, text accepted so far)."""

from __future__ import annotations

import ctypes
from typing import Any

import numpy as np

from ialp.errors import BackendError, ConfigError

__all__ = ["GrammarSampler"]


class GrammarSampler:
    """One GBNF grammar state (a llama.cpp grammar sampler) for one sequence.

    The set of tokens allowed next depends only on the grammar and the text accepted so far,
    so it is memoised on that pair (``cache``, shared by all samples and calls): the samples
    of one call, and the steps of a planner, pass through the same states again and again.
    """

    def __init__(
        self,
        lib: Any,
        vocab: Any,
        text: str,
        n_vocab: int,
        cache: dict[tuple[str, bytes], np.ndarray],
    ) -> None:
        self._lib = lib
        ptr = lib.llama_sampler_init_grammar(vocab, text.encode("utf-8"), b"root")
        if not ptr:
            raise ConfigError(
                "the GBNF grammar does not parse (llama.cpp printed the reason on stderr); "
                'it needs a \'root\' rule, e.g. root ::= "(" [a-z ]+ ")"'
            )
        self._ptr = ptr
        self._text = text
        self._n_vocab = n_vocab
        self._cache = cache
        self._accepted = b""
        self._one = (lib.llama_token_data * 1)()
        self._one_arr = lib.llama_token_data_array(
            data=ctypes.cast(self._one, lib.llama_token_data_p), size=1, selected=-1, sorted=False
        )

    def accepts(self, token: int) -> bool:
        self._one[0].id = token
        self._one[0].logit = 0.0
        self._one[0].p = 0.0
        self._one_arr.size = 1
        self._one_arr.selected = -1
        self._lib.llama_sampler_apply(self._ptr, ctypes.byref(self._one_arr))
        return bool(np.isfinite(self._one[0].logit))

    def allowed(self) -> np.ndarray:
        key = (self._text, self._accepted)
        ids = self._cache.get(key)
        if ids is None:
            data = np.zeros(
                self._n_vocab,
                dtype=np.dtype(
                    [("id", np.intc), ("logit", np.single), ("p", np.single)], align=True
                ),
            )
            data["id"] = np.arange(self._n_vocab, dtype=np.intc)
            arr = self._lib.llama_token_data_array(
                data=data.ctypes.data_as(self._lib.llama_token_data_p),
                size=self._n_vocab,
                selected=-1,
                sorted=False,
            )
            self._lib.llama_sampler_apply(self._ptr, ctypes.byref(arr))
            if arr.size != self._n_vocab:  # the sampler must only mask, never drop entries
                raise BackendError("the grammar sampler changed the candidate list")
            ids = np.flatnonzero(np.isfinite(data["logit"]))
            if len(self._cache) >= 4096:
                self._cache.pop(next(iter(self._cache)))
            self._cache[key] = ids
        return ids

    def accept(self, token: int, piece: bytes) -> None:
        self._lib.llama_sampler_accept(self._ptr, token)
        self._accepted += piece

    def close(self) -> None:
        if self._ptr:
            self._lib.llama_sampler_free(self._ptr)
            self._ptr = None
