"""The KV cache of the embedded backend's llama.cpp context, as ialp drives it.

Sequence 0 holds the prompt; the tokens it holds are remembered, so that a new prompt reuses
the longest common prefix (:meth:`KVCache.prefill`). Samples and scored continuations run in
sequences ``1..parallel`` that share the prompt's cells (:meth:`KVCache.share_prefix`) and are
dropped after. Every batch is padded with a scratch sequence to a multiple of the model's
``batch_multiple``, so a text gets the same logits however the cache was filled (see
``docs/llm.md``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ialp.errors import BackendError, ConfigError

__all__ = ["KVCache"]


class KVCache:
    """The context's memory, its batch buffer and what sequence 0 holds."""

    def __init__(
        self,
        lib: Any,
        ctx: Any,
        *,
        n_vocab: int,
        batch_size: int,
        n_seq: int,
        multiple: int,
        step: int,
        scratch: int,
    ) -> None:
        self._lib = lib
        self._ctx = ctx
        self._mem = lib.llama_get_memory(ctx)
        self._batch = lib.llama_batch_init(batch_size, 0, n_seq)
        self._n_ctx = lib.llama_n_ctx(ctx)
        self._n_vocab = n_vocab
        self._multiple = multiple
        self._scratch = scratch
        self.step = step  # prompt chunk size: a multiple of the padding unit
        self.tokens: list[int] = []  # tokens of sequence 0 in the cache
        self._last_logits: tuple[int, np.ndarray] | None = None

    @property
    def n_ctx(self) -> int:
        return int(self._n_ctx)

    def share_prefix(self, seq: int, n: int) -> None:
        """Let sequence ``seq`` see the first ``n`` cells of sequence 0."""
        self._lib.llama_memory_seq_cp(self._mem, 0, seq, 0, n)

    def close(self) -> None:
        self._lib.llama_batch_free(self._batch)

    def decode(self, entries: Sequence[tuple[int, int, Sequence[int], bool]]) -> list[int]:
        """Decode one batch of ``(token, pos, seq_ids, want_logits)``; return the batch rows
        that carry logits (read them with :meth:`logits` before the next decode).

        llama.cpp's CPU kernels depend on the batch size: a one-token batch runs matrix-vector
        code, and with repacked K-quant weights (Gemma's Q4_K) rows outside full blocks take
        another path; their logits differ by up to ~0.3 nat. Every batch is therefore padded
        with tokens of the scratch sequence to a multiple of the model's ``batch_multiple``
        (found by measuring: SmolLM2 2, Gemma 3 8), so a text gets the same log-probability
        however the cache was filled and however many sequences ran beside it.
        """
        pad = -len(entries) % self._multiple
        if pad:
            filler = entries[0][0]
            entries = [*entries, *((filler, i, (self._scratch,), False) for i in range(pad))]
        b = self._batch
        rows = []
        for i, (tok, pos, seqs, want) in enumerate(entries):
            b.token[i] = tok
            b.pos[i] = pos
            b.n_seq_id[i] = len(seqs)
            for j, s in enumerate(seqs):
                b.seq_id[i][j] = s
            b.logits[i] = 1 if want else 0
            if want:
                rows.append(i)
        b.n_tokens = len(entries)
        rc = self._lib.llama_decode(self._ctx, b)
        if pad:
            self._lib.llama_memory_seq_rm(self._mem, self._scratch, -1, -1)
        if rc != 0:
            self.reset()
            raise BackendError(
                f"llama.cpp could not decode a batch of {len(entries)} tokens (code {rc}); "
                f"the context holds {self._n_ctx} tokens"
            )
        return rows

    def logits(self, row: int) -> np.ndarray:
        ptr = self._lib.llama_get_logits_ith(self._ctx, row)
        if not ptr:
            raise BackendError(f"llama.cpp has no logits for batch row {row}")
        return np.ctypeslib.as_array(ptr, shape=(self._n_vocab,))

    def reset(self) -> None:
        self._lib.llama_memory_clear(self._mem, True)
        self.tokens = []
        self._last_logits = None

    def drop(self, seqs: Sequence[int]) -> None:
        for s in seqs:
            self._lib.llama_memory_seq_rm(self._mem, s, -1, -1)

    def prefill(self, tokens: list[int]) -> tuple[np.ndarray, int]:
        """Bring sequence 0 to ``tokens`` reusing the common prefix; return the logits after
        the last token and how many tokens were reused."""
        n = len(tokens)
        if n >= self._n_ctx:
            raise ConfigError(
                f"the prompt has {n} tokens, more than the context of {self._n_ctx} (raise n_ctx)"
            )
        common = 0
        for a, b in zip(self.tokens, tokens, strict=False):
            if a != b:
                break
            common += 1
        saved = self._last_logits
        if common == n == len(self.tokens) and saved is not None and saved[0] == n:
            return saved[1], n
        if common == n:
            common = n - 1  # the last token must run again to give its logits
        if not self._lib.llama_memory_seq_rm(self._mem, -1, common, -1):
            self.reset()
            common = 0
        self.tokens = tokens[:common]
        self._last_logits = None
        step = self.step
        pos = common
        row = -1
        while pos < n:
            chunk = tokens[pos : pos + step]
            last = pos + len(chunk) == n
            entries = [
                (t, pos + i, (0,), last and i == len(chunk) - 1) for i, t in enumerate(chunk)
            ]
            rows = self.decode(entries)
            self.tokens.extend(chunk)
            pos += len(chunk)
            if last:
                row = rows[-1]
        logits = self.logits(row).copy()
        self._last_logits = (n, logits)
        return logits, common
