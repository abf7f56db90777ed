"""The embedded backend: a GGUF model from a PyPI package, run in-process by llama.cpp.

It evaluates a prompt once (logits only where a token is sampled or scored; never
``logits_all``), reuses the longest cached token prefix of the previous call, samples ``n``
answers in parallel on shared prompt cells, and scores continuations as a token tree on top of
the cached prefix. Log-probabilities are the model's own at temperature 1, also under
``temperature``, ``top_p`` and a grammar. How it evaluates, what the numbers mean, its
numerical reproducibility (as measured) and how to install the runtime on machines that
advertise AMX are in ``docs/llm.md``. The GBNF grammar sampler is in
:mod:`ialp.llm.llamacpp_grammar`.
"""

from __future__ import annotations

import contextlib
import itertools
import logging
import os
import sys
import threading
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ialp.errors import BackendError, BackendUnavailable, ConfigError
from ialp.llm.base import (
    BackendBase,
    GenerateArgs,
    StatsCounter,
    derive_seed,
)
from ialp.llm.chat import ChatTemplate, JinjaChatTemplate, PlainChatTemplate
from ialp.llm.llamacpp_grammar import GrammarSampler
from ialp.llm.llamacpp_kv import KVCache
from ialp.llm.models import locate_model
from ialp.llm.options import LlamaCppOptions
from ialp.llm.sampling import choose_token, logsumexp
from ialp.llm.types import BackendStats, Completion, Prompt, Scored, TokenLogprob

__all__ = ["LlamaCppBackend", "LlamaCppOptions"]

log = logging.getLogger(__name__)

_INSTALL = "pip install 'llama-cpp-python>=0.3.36'"
#: the low-level llama.cpp functions this backend drives
_NEEDED = (
    "llama_init_from_model",
    "llama_get_memory",
    "llama_memory_seq_rm",
    "llama_memory_seq_cp",
    "llama_memory_clear",
    "llama_batch_init",
    "llama_get_logits_ith",
    "llama_sampler_init_grammar",
    "llama_vocab_is_eog",
    "LLAMA_FLASH_ATTN_TYPE_DISABLED",
)


@dataclass
class _Sample:
    rng: np.random.Generator
    grammar: GrammarSampler | None
    ids: list[int]
    logprobs: list[float]
    pieces: list[bytes]
    logits: np.ndarray
    finish: str = ""
    end_logprob: float | None = None
    cut: int | None = None  # byte length of the text when a stop string cut it


class LlamaCppBackend(BackendBase):
    """Embedded llama.cpp backend (see the module documentation)."""

    name = "llama-cpp"

    def __init__(self, options: LlamaCppOptions | None = None, **kwargs: Any) -> None:
        if options is None:
            options = LlamaCppOptions(**kwargs)
        elif kwargs:
            raise ConfigError("pass either options= or keyword options, not both")
        self.options = options
        if options.passive_wait and "llama_cpp" not in sys.modules:
            # read by OpenMP when llama.cpp's CPU library loads, i.e. at the first import
            os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
        try:
            import llama_cpp
        except ImportError:
            raise BackendUnavailable(
                f"the llama-cpp backend needs llama-cpp-python: {_INSTALL}"
            ) from None
        missing = [f for f in _NEEDED if not hasattr(llama_cpp, f)]
        if missing:
            raise BackendUnavailable(
                f"llama-cpp-python {getattr(llama_cpp, '__version__', '?')} lacks "
                f"{', '.join(missing)}: {_INSTALL}"
            )
        self._lib = llama_cpp
        t0 = time.perf_counter()
        cache_dir = Path(options.cache_dir) if options.cache_dir else None
        if options.model_path:
            path = Path(options.model_path).expanduser()
            if not path.is_file():
                raise ConfigError(f"llama-cpp backend: model_path {str(path)!r} is not a file")
            self.model = path.stem
            template_kind = "auto"
            multiple = 8
        else:
            source, path = locate_model(options.model, cache_dir)
            self.model = source.name
            template_kind = source.chat_template
            multiple = source.batch_multiple
        self._multiple = max(2, options.batch_multiple or multiple)
        # chunks of a long prompt stay multiples of the padding unit
        self._step = max(self._multiple, options.n_batch - options.n_batch % self._multiple)
        # one decode call is one micro-batch: a split would break the padding rule
        cap = max(self._step, -(-options.parallel // self._multiple) * self._multiple)
        self.model_path = path
        try:
            # The Llama object loads weights, tokenizer and metadata. Its own context is kept
            # tiny: decoding runs in a context made below with several sequences.
            self._llm = llama_cpp.Llama(
                model_path=str(path),
                n_ctx=64,
                n_batch=64,
                n_threads=options.n_threads,
                verbose=options.verbose,
            )
        except (ValueError, RuntimeError, OSError) as e:
            raise BackendError(f"llama.cpp could not load {path}: {e}") from None
        self._n_vocab = self._llm.n_vocab()
        self._vocab = llama_cpp.llama_model_get_vocab(self._llm.model)
        # sequence 0: the prompt; 1..parallel: samples or continuations; the last one: scratch
        self._n_seq = options.parallel + 2
        self._scratch = options.parallel + 1
        params = llama_cpp.llama_context_default_params()
        params.n_ctx = options.n_ctx
        params.n_batch = cap
        params.n_ubatch = cap
        params.n_seq_max = self._n_seq
        params.n_threads = options.n_threads
        params.n_threads_batch = options.n_threads
        params.kv_unified = True  # sequences share the prompt's cells
        params.swa_full = True  # sliding-window layers keep every cell, so rollback is exact
        # CPU flash attention computes in half precision: a prompt evaluated in two parts would
        # give other logits than in one part (up to 0.1 nat here), so the cache would not be exact
        params.flash_attn_type = llama_cpp.LLAMA_FLASH_ATTN_TYPE_DISABLED
        params.no_perf = True
        ctx = llama_cpp.llama_init_from_model(self._llm.model, params)
        if not ctx:
            self._llm.close()
            raise BackendError(
                f"llama.cpp could not make a context of {options.n_ctx} tokens for {path}"
            )
        self._ctx = ctx
        self._kv = KVCache(
            llama_cpp,
            ctx,
            n_vocab=self._n_vocab,
            batch_size=cap,
            n_seq=self._n_seq,
            multiple=self._multiple,
            step=self._step,
            scratch=self._scratch,
        )
        self._n_ctx = self._kv.n_ctx
        self._template = self._make_template(template_kind)
        self._eos = self._llm.token_eos()
        self._pieces: dict[int, bytes] = {}
        self._allowed: dict[tuple[str, bytes], np.ndarray] = {}  # grammar state -> tokens
        self._lock = threading.RLock()
        self._stats = StatsCounter()
        self._calls = 0
        self.load_s = time.perf_counter() - t0
        log.info("loaded %s (%s) in %.2f s", self.model, path, self.load_s)

    def __repr__(self) -> str:
        return f"LlamaCppBackend(model={self.model!r}, n_ctx={self._n_ctx})"

    # -- text <-> tokens ---------------------------------------------------------------------

    def _make_template(self, kind: str) -> ChatTemplate:
        wanted = self.options.chat_template if self.options.chat_template != "auto" else kind
        source = self._llm.metadata.get("tokenizer.chat_template")
        if wanted == "plain" or (wanted == "auto" and not source):
            return PlainChatTemplate()
        if not source:
            raise ConfigError(
                f"model {self.model!r} has no chat template in its GGUF file; "
                "use chat_template='plain'"
            )
        bos = self._llm.token_bos()
        eos = self._llm.token_eos()
        return JinjaChatTemplate(
            source,
            bos_token=self._token_text(bos) if bos >= 0 else "",
            eos_token=self._token_text(eos) if eos >= 0 else "",
        )

    def _token_text(self, token: int) -> str:
        return self._llm.detokenize([token], special=True).decode("utf-8", errors="replace")

    def _piece(self, token: int) -> bytes:
        piece = self._pieces.get(token)
        if piece is None:
            piece = self._llm.detokenize([token], special=False)
            self._pieces[token] = piece
        return piece

    @property
    def chat_template(self) -> ChatTemplate:
        return self._template

    def render(self, prompt: Prompt) -> str:
        """The text the model reads for ``prompt`` (a chat rendered with its turn opened)."""
        if isinstance(prompt, str):
            return prompt
        for m in prompt:
            if m.image is not None:
                raise BackendError(
                    f"the llama-cpp backend ({self.model}) cannot read images; "
                    "use a vision model through the openai backend"
                )
        return self._template.render(prompt)

    def tokenize(self, text: str, *, prompt: bool = True) -> list[int]:
        """Token ids of ``text``: a prompt gets BOS (where the model wants it) and special
        tokens parsed; a continuation gets neither."""
        return self._llm.tokenize(text.encode("utf-8"), add_bos=prompt, special=prompt)

    def prompt_tokens(self, prompt: Prompt) -> list[int]:
        tokens = self.tokenize(self.render(prompt))
        if not tokens:
            raise ConfigError("the prompt has no tokens")
        return tokens

    def _end_tokens(self, prompt: Prompt) -> list[int]:
        if isinstance(prompt, str):
            return [self._eos]
        return self._llm.tokenize(
            self._template.end_text.encode("utf-8"), add_bos=False, special=True
        )

    # -- generation --------------------------------------------------------------------------

    @contextlib.contextmanager
    def _enter(self, kind: str, prompt: Prompt, detail: Any) -> Iterator[None]:
        with self._lock:
            self._check_open()
            if kind == "generate":
                self._calls += 1
            yield

    def _sample(self, prompt: Prompt, args: GenerateArgs, t0: float) -> list[Completion]:
        tokens = self.prompt_tokens(prompt)
        P = len(tokens)
        if P + args.max_tokens > self._n_ctx:
            raise ConfigError(
                f"prompt ({P} tokens) + max_tokens ({args.max_tokens}) exceed the context "
                f"of {self._n_ctx} tokens (raise n_ctx or lower max_tokens)"
            )
        if P + args.n * args.max_tokens >= self._n_ctx:
            group = max(1, (self._n_ctx - P - 1) // args.max_tokens)
        else:
            group = args.n
        group = 1 if self.options.exact else min(group, self.options.parallel)
        stops = tuple(args.stop) + (self._template.stops if not isinstance(prompt, str) else ())
        base_seed = (
            args.seed if args.seed is not None else derive_seed(self.options.seed, self._calls)
        )
        logits, cached = self._kv.prefill(tokens)
        prefill_s = time.perf_counter() - t0
        out: list[Completion] = []
        for start in range(0, args.n, group):
            idx = list(range(start, min(args.n, start + group)))
            samples = self._sample_group(P, logits, idx, args, stops, base_seed)
            for smp in samples:
                # only the first answer paid for the prompt; the others reused all of it
                out.append(self._completion(smp, P, cached if not out else P, prefill_s))
        elapsed = time.perf_counter() - t0
        out = [_with_latency(c, elapsed) for c in out]
        self._stats.add(
            calls=1,
            prompt_tokens=P,
            cached_tokens=cached,
            generated_tokens=sum(c.completion_tokens for c in out),
            seconds=elapsed,
        )
        return out

    def _sample_group(
        self,
        P: int,
        logits: np.ndarray,
        idx: list[int],
        args: GenerateArgs,
        stops: tuple[str, ...],
        base_seed: int,
    ) -> list[_Sample]:
        samples: list[_Sample] = []
        seqs = [k + 1 for k in range(len(idx))]
        try:
            for i in idx:
                grammar = (
                    GrammarSampler(
                        self._lib, self._vocab, args.grammar, self._n_vocab, self._allowed
                    )
                    if args.grammar is not None
                    else None
                )
                samples.append(
                    _Sample(
                        rng=np.random.default_rng(derive_seed(base_seed, i)),
                        grammar=grammar,
                        ids=[],
                        logprobs=[],
                        pieces=[],
                        logits=logits,
                    )
                )
            for s in seqs:
                self._kv.share_prefix(s, P)
            stop_bytes = [s.encode("utf-8") for s in stops]
            for step in range(args.max_tokens):
                entries = []
                live = []
                for seq, smp in zip(seqs, samples, strict=True):
                    if smp.finish:
                        continue
                    self._advance(smp, args, stop_bytes)
                    if smp.finish:
                        continue
                    if step == args.max_tokens - 1:
                        smp.finish = "length"
                        continue
                    entries.append((smp.ids[-1], P + step, (seq,), True))
                    live.append(smp)
                if not entries:
                    break
                rows = self._kv.decode(entries)
                for smp, row in zip(live, rows, strict=True):
                    smp.logits = self._kv.logits(row).copy()
        finally:
            for smp in samples:
                if smp.grammar is not None:
                    smp.grammar.close()
            self._kv.drop(seqs)
        return samples

    def _advance(self, smp: _Sample, args: GenerateArgs, stop_bytes: list[bytes]) -> None:
        """Draw one token for ``smp`` and update its state."""
        logits = smp.logits
        g = smp.grammar
        token = choose_token(
            logits,
            temperature=args.temperature,
            top_p=args.top_p,
            rng=smp.rng,
            constraint=g,
        )
        lp = float(logits[token]) - logsumexp(logits)
        if self._lib.llama_vocab_is_eog(self._vocab, token):
            smp.finish = "stop"
            smp.end_logprob = lp
            return
        piece = self._piece(token)
        if g is not None:
            g.accept(token, piece)
        smp.ids.append(token)
        smp.logprobs.append(lp)
        smp.pieces.append(piece)
        if stop_bytes:
            text = b"".join(smp.pieces)
            tail_from = max(0, len(text) - len(smp.pieces[-1]) - max(map(len, stop_bytes)))
            cuts = [c for c in (text.find(s, tail_from) for s in stop_bytes) if c >= 0]
            if cuts:
                smp.cut = min(cuts)
                smp.finish = "stop"

    def _completion(self, smp: _Sample, P: int, cached: int, prefill_s: float) -> Completion:
        ids, lps, pieces = smp.ids, smp.logprobs, smp.pieces
        if smp.cut is not None:
            keep, offset = 0, 0
            for piece in pieces:
                if offset >= smp.cut:
                    break
                offset += len(piece)
                keep += 1
            ids, lps, pieces = ids[:keep], lps[:keep], pieces[:keep]
            text = b"".join(pieces)[: smp.cut].decode("utf-8", errors="replace")
        else:
            text = b"".join(pieces).decode("utf-8", errors="replace")
        tokens = tuple(
            TokenLogprob(p.decode("utf-8", errors="replace"), lp)
            for p, lp in zip(pieces, lps, strict=True)
        )
        return Completion(
            text=text,
            tokens=tokens,
            logprob=float(sum(lps)),
            finish_reason=smp.finish or "length",
            prompt_tokens=P,
            cached_tokens=cached,
            completion_tokens=len(smp.ids),
            latency_s=prefill_s,
            end_logprob=smp.end_logprob,
            backend=self.name,
            model=self.model,
        )

    # -- scoring -----------------------------------------------------------------------------

    def _score(self, prefix: Prompt, conts: Sequence[str], *, include_end: bool) -> list[Scored]:
        t0 = time.perf_counter()
        tokens = self.prompt_tokens(prefix)
        P = len(tokens)
        end = self._end_tokens(prefix) if include_end else []
        cont_ids = []
        for c in conts:
            ids = self._llm.tokenize(c.encode("utf-8"), add_bos=False, special=False) + end
            if not ids:
                raise ConfigError(f"the continuation {c!r} has no tokens")
            if P + len(ids) >= self._n_ctx:
                raise ConfigError(
                    f"prefix ({P} tokens) + continuation ({len(ids)} tokens) exceed the "
                    f"context of {self._n_ctx} tokens"
                )
            cont_ids.append(ids)
        prefix_logits, cached = self._kv.prefill(tokens)
        logprobs: list[list[float]] = [[] for _ in conts]
        group = 1 if self.options.exact else self.options.parallel
        for start in range(0, len(conts), group):
            members = list(range(start, min(len(conts), start + group)))
            self._score_group(
                P, prefix_logits, [cont_ids[i] for i in members], [logprobs[i] for i in members]
            )
        elapsed = time.perf_counter() - t0
        out = []
        for c, ids, lps in zip(conts, cont_ids, logprobs, strict=True):
            toks = tuple(
                TokenLogprob(self._piece(t).decode("utf-8", errors="replace"), lp)
                for t, lp in zip(ids, lps, strict=True)
            )
            out.append(
                Scored(
                    text=c,
                    logprob=float(sum(lps)),
                    tokens=toks,
                    prefix_tokens=P,
                    cached_tokens=cached,
                    latency_s=elapsed,
                )
            )
        self._stats.add(
            calls=1,
            prompt_tokens=P,
            cached_tokens=cached,
            scored_tokens=sum(len(i) for i in cont_ids),
            seconds=elapsed,
        )
        return out

    def _score_group(
        self,
        P: int,
        prefix_logits: np.ndarray,
        conts: list[list[int]],
        out: list[list[float]],
    ) -> None:
        """Score up to ``parallel`` token lists as one trie on top of the prefix."""
        # trie nodes: token, depth, parent (-1: the prefix), sequences through it
        node_of: dict[tuple[int, int], int] = {}
        tokens: list[int] = []
        depth: list[int] = []
        seqs: list[list[int]] = []
        paths: list[list[int]] = []
        for k, ids in enumerate(conts):
            parent = -1
            path = []
            for d, t in enumerate(ids):
                key = (parent, t)
                node = node_of.get(key)
                if node is None:
                    node = len(tokens)
                    node_of[key] = node
                    tokens.append(t)
                    depth.append(d)
                    seqs.append([])
                seqs[node].append(k + 1)
                path.append(node)
                parent = node
            paths.append(path)
        # a node needs logits when some path continues after it
        needs = [False] * len(tokens)
        for path in paths:
            for node in path[:-1]:
                needs[node] = True
        if P + len(tokens) > self._n_ctx:
            raise ConfigError(
                f"prefix ({P} tokens) + {len(tokens)} continuation tokens exceed the context "
                f"of {self._n_ctx} tokens (raise n_ctx or lower parallel)"
            )
        used = list(range(1, len(conts) + 1))
        wanted: dict[int, list[int]] = {}  # node -> child tokens whose logprob we need
        for path in paths:
            for a, b in itertools.pairwise(path):
                wanted.setdefault(a, []).append(tokens[b])
        child_lp: dict[tuple[int, int], float] = {}
        prefix_lse = logsumexp(prefix_logits)
        try:
            for s in used:
                self._kv.share_prefix(s, P)
            step = self._kv.step
            for begin in range(0, len(tokens), step):
                nodes = range(begin, min(len(tokens), begin + step))
                entries = [(tokens[i], P + depth[i], seqs[i], needs[i]) for i in nodes]
                rows = self._kv.decode(entries)
                with_logits = [i for i in nodes if needs[i]]
                for node, row in zip(with_logits, rows, strict=True):
                    logits = self._kv.logits(row)
                    lse = logsumexp(logits)
                    for t in wanted.get(node, ()):
                        child_lp[(node, t)] = float(logits[t]) - lse
        finally:
            self._kv.drop(used)
        for ids, path, lps in zip(conts, paths, out, strict=True):
            lps.append(float(prefix_logits[ids[0]]) - prefix_lse)
            for a, t in zip(path[:-1], ids[1:], strict=True):
                lps.append(child_lp[(a, t)])

    # -- bookkeeping -------------------------------------------------------------------------

    def _check_open(self) -> None:
        if self._ctx is None:
            raise BackendError(f"the llama-cpp backend ({self.model}) was closed")

    def clear_cache(self) -> None:
        """Forget the cached prompt: the next call evaluates its whole prompt."""
        with self._lock:
            self._check_open()
            self._kv.reset()

    @property
    def cached_tokens(self) -> int:
        """How many prompt tokens the KV cache holds now."""
        return len(self._kv.tokens)

    def stats(self) -> BackendStats:
        return self._stats.snapshot()

    def close(self) -> None:
        with self._lock:
            if self._ctx is None:
                return
            self._kv.close()
            self._lib.llama_free(self._ctx)
            self._ctx = None
            self._llm.close()

    def __del__(self) -> None:
        with contextlib.suppress(Exception):  # at interpreter exit the library may be gone
            self.close()


def _with_latency(c: Completion, seconds: float) -> Completion:
    data = c.to_dict()
    data["latency_s"] = seconds
    return Completion.from_dict(data)
