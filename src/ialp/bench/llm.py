"""Benchmark of the LLM backends: load, memory, throughput, prefix cache, K candidates, scoring.

``run_llm_bench(targets)`` measures, for each target (``"llama-cpp:smollm2-135m"``,
``"llama-cpp:gemma3-270m"``, ``"openai"``, ...):

* ``load_s``: time to make the backend (model file located, weights loaded);
* ``rss_mib``: resident memory added by the backend and its work (VmRSS after - before);
* ``prompt_tok_s``: tokens per second evaluating the planner prompt from an empty cache;
* ``gen_tok_s``: generated tokens per second (one sample, prompt already cached);
* ``k_cold_s`` / ``k_cached_s``: wall time of ``K`` grammar-constrained candidate actions,
  each with its summed log-probability, from an empty cache, and at the next planning step
  whose prompt shares the stable prefix (system text, domain, objects) with the previous
  one; ``cache_speedup`` is their ratio and ``cached_share`` the part of the step-2 prompt
  served from the cache;
* ``score_s``: time to score 20 known candidate actions after the cached prompt.

The prompt is the planner's own (:class:`ialp.planner.prompts.PlannerPrompt`, as the default
preset writes it: role, the room domain, the example problem and two worked examples, then the
instruction, the last action and the PDDL problem of *Take pillbox* with all 14 objects); the
candidates are sampled under the planner's action grammar over those objects, and the scored
actions are the ones exhaustive selection would score at that step (the gate-passing actions
first). Step 1 is the state after ``(move drawer)``: the static prefix is shared.
"""

from __future__ import annotations

import contextlib
import importlib.util
import logging
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from ialp.errors import IalpError
from ialp.llm import MODELS, Backend, Message, make_backend

__all__ = [
    "TARGETS",
    "LLMBenchResult",
    "action_grammar_text",
    "bench_llm_command",
    "bench_table",
    "default_targets",
    "known_actions",
    "planner_prompt",
    "run_llm_bench",
]

log = logging.getLogger(__name__)

#: Printed targets for the default embedded model on a 2-core CPU (not enforced).
TARGETS = {"k_cached_s": 1.5, "score_s": 1.0, "rss_mib": 1024.0}

#: The task whose planner prompt is timed: the room domain with all 14 of its objects.
BENCH_TASK = "take_pillbox"
#: How many known actions are scored after the cached prompt.
N_SCORED = 20


def _bench_situation() -> tuple[Any, Any, tuple[Any, Any]]:
    """The task, the planner prompt builder, and its state at step 0 and after ``(move
    drawer)``, built with the planner's own code (the default preset's two worked examples)."""
    from ialp.pddl.model import GroundAction
    from ialp.pddl.semantics import Semantics
    from ialp.planner.examples import worked_examples
    from ialp.planner.prompts import PlannerPrompt
    from ialp.tasks import get_task

    task = get_task(BENCH_TASK)
    prompt = PlannerPrompt(task.domain, "compact", tuple(worked_examples(task.name, 2)))
    sem = Semantics(task.domain, task.objects)
    after = sem.apply(task.init, GroundAction("move", ("drawer",)))
    return task, prompt, (task.init, after)


def planner_prompt(step: int = 0) -> tuple[Message, ...]:
    """The planner's real chat for the room task at step 0 (start) or 1 (after ``(move
    drawer)``), as :class:`ialp.planner.prompts.PlannerPrompt` writes it."""
    from ialp.pddl.writer import write_problem

    if step not in (0, 1):
        raise ValueError("step is 0 or 1")
    task, prompt, states = _bench_situation()
    problem = write_problem(task.domain, task.objects, states[step], task.goal, name="current")
    last = "none yet" if step == 0 else "(move drawer) succeeded"
    return prompt.step(task.instruction, last, problem)


def action_grammar_text() -> str:
    """The planner's grammar of well-formed actions over the task's objects."""
    from ialp.planner.grammar import action_grammar
    from ialp.tasks import get_task

    task = get_task(BENCH_TASK)
    return action_grammar(task.domain, task.objects)


def known_actions(n: int = N_SCORED) -> tuple[str, ...]:
    """``n`` ground actions to score at step 1: those the gate lets through first, then
    others in the domain's order (what exhaustive selection scores)."""
    from ialp.pddl.semantics import Semantics
    from ialp.planner.gate import FeasibilityGate

    task, _, states = _bench_situation()
    sem = Semantics(task.domain, task.objects)
    passing = FeasibilityGate(sem).passing(states[1], task.goal)
    rest = [a for a in sem.ground_actions if a not in passing]
    return tuple(str(a) for a in [*passing, *rest][:n])


@dataclass(frozen=True)
class LLMBenchResult:
    """Figures of one backend/model; ``error`` is set when it could not run."""

    target: str
    backend: str
    model: str
    k: int
    load_s: float | None = None
    rss_mib: float | None = None
    prompt_tokens: int | None = None
    prompt_tok_s: float | None = None
    gen_tok_s: float | None = None
    k_cold_s: float | None = None
    k_cached_s: float | None = None
    cache_speedup: float | None = None
    cached_share: float | None = None
    score_n: int = N_SCORED
    score_s: float | None = None
    candidates: tuple[tuple[str, float], ...] = ()
    error: str | None = None
    notes: tuple[str, ...] = field(default_factory=tuple)


def _rss_mib() -> float | None:
    try:
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        return None
    return None


def default_targets(environ: dict[str, str] | None = None) -> list[str]:
    """Every embedded model whose package is installed, plus ``openai`` when an endpoint is
    configured (``IALP_LLM_BASE_URL``); the scripted test double is never benchmarked."""
    env = os.environ if environ is None else environ
    out = []
    if importlib.util.find_spec("llama_cpp") is not None:
        for spec in MODELS:
            try:
                source = spec.make()
                if importlib.util.find_spec(source.package.replace("-", "_")) is not None:
                    out.append(f"llama-cpp:{spec.name}")
            except (ImportError, ValueError):
                continue
    if env.get("IALP_LLM_BASE_URL"):
        out.append("openai")
    return out


def _split(target: str) -> tuple[str, dict[str, Any]]:
    backend, _, model = target.partition(":")
    return backend, ({"model": model} if model else {})


def _timed(fn: Callable[[], Any]) -> tuple[Any, float]:
    t0 = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0


def _bench_one(target: str, k: int, seed: int, make: Callable[..., Backend]) -> LLMBenchResult:
    name, overrides = _split(target)
    rss0 = _rss_mib()
    backend, load_s = _timed(lambda: make(name, **overrides))
    model = backend.model
    notes: list[str] = []
    try:
        clear = getattr(backend, "clear_cache", None)
        step0, step1 = planner_prompt(0), planner_prompt(1)
        grammar, scored_actions = action_grammar_text(), list(known_actions())
        # prompt throughput from an empty cache
        if clear is not None:
            clear()
        else:
            notes.append("no cache control: the endpoint may cache across calls")
        scored, t_prompt = _timed(lambda: backend.score(step0, scored_actions[:1]))
        prompt_tokens = scored[0].prefix_tokens or None
        prompt_tok_s = prompt_tokens / t_prompt if prompt_tokens else None
        # K candidates, cold then at the next step (stable prefix cached)
        if clear is not None:
            clear()
        gen = dict(n=k, max_tokens=24, temperature=1.0, grammar=grammar, seed=seed)
        _, k_cold = _timed(lambda: backend.generate(step0, **gen))
        cands, k_cached = _timed(lambda: backend.generate(step1, **gen))
        c0 = cands[0]
        cached_share = c0.cached_tokens / c0.prompt_tokens if c0.prompt_tokens else None
        # scoring 20 known actions after the cached prompt
        _, score_s = _timed(lambda: backend.score(step1, scored_actions))
        # free generation speed on the cached prompt
        free = backend.generate(step1, n=1, max_tokens=48, temperature=0.8, seed=seed)[0]
        gen_tok_s = free.completion_tokens / free.latency_s if free.latency_s > 0 else None
        ranked = sorted(((c.text, c.logprob) for c in cands), key=lambda t: -t[1])
        return LLMBenchResult(
            target=target,
            backend=name,
            model=model,
            k=k,
            load_s=load_s,
            rss_mib=(_rss_mib() or 0.0) - rss0 if rss0 is not None else None,
            prompt_tokens=prompt_tokens,
            prompt_tok_s=prompt_tok_s,
            gen_tok_s=gen_tok_s,
            k_cold_s=k_cold,
            k_cached_s=k_cached,
            cache_speedup=k_cold / k_cached if k_cached > 0 else None,
            cached_share=cached_share,
            score_s=score_s,
            candidates=tuple(ranked),
            notes=tuple(notes),
        )
    finally:
        backend.close()


def run_llm_bench(
    targets: Sequence[str] | None = None,
    *,
    k: int = 4,
    seed: int = 0,
    make: Callable[..., Backend] = make_backend,
) -> list[LLMBenchResult]:
    """Benchmark each target (``backend`` or ``backend:model``); see the module doc.

    A target that cannot run (package missing, endpoint down) gives a result with ``error``
    set instead of raising.
    """
    if k < 1:
        raise ValueError("k must be >= 1")
    results = []
    for target in targets if targets is not None else default_targets():
        name, overrides = _split(target)
        try:
            results.append(_bench_one(target, k, seed, make))
        except IalpError as e:
            log.warning("LLM bench %s: %s", target, e)
            results.append(
                LLMBenchResult(target, name, overrides.get("model", ""), k, error=str(e))
            )
    return results


_ROWS: tuple[tuple[str, str, str], ...] = (
    ("load_s", "load time", "{:.2f} s"),
    ("rss_mib", "RSS delta", "{:.0f} MiB"),
    ("prompt_tokens", "planner prompt", "{} tokens"),
    ("prompt_tok_s", "prompt eval", "{:.0f} tok/s"),
    ("gen_tok_s", "generation", "{:.1f} tok/s"),
    ("k_cold_s", "K candidates, cold", "{:.2f} s"),
    ("k_cached_s", "K candidates, prefix cached", "{:.2f} s"),
    ("cached_share", "  prompt served from cache", "{:.0%}"),
    ("cache_speedup", "  cache speed-up", "{:.1f}x"),
    ("score_s", "score 20 known actions", "{:.2f} s"),
)


def _cell(r: LLMBenchResult, key: str, fmt: str) -> str:
    value = getattr(r, key)
    if value is None:
        return "-"
    text = fmt.format(value)
    target = TARGETS.get(key)
    if target is not None and r.backend == "llama-cpp":
        text += " ok" if value <= target else f" (target <= {target:g})"
    return text


def bench_table(results: Sequence[LLMBenchResult]) -> Any:
    """A ``rich.table.Table``: one row per figure, one column per target."""
    from rich.table import Table

    k = results[0].k if results else 4
    table = Table(
        title=f"LLM backends (K={k} candidates, the planner prompt of {BENCH_TASK}, 14 objects)"
    )
    table.add_column("figure")
    for r in results:
        table.add_column(r.target, justify="right")
    if any(r.error for r in results):
        table.add_row("error", *[(r.error or "")[:60] for r in results])
    for key, label, fmt in _ROWS:
        table.add_row(label.replace("K ", f"{k} "), *[_cell(r, key, fmt) for r in results])
    table.add_row(
        "best candidate",
        *[
            f"{r.candidates[0][0]} {r.candidates[0][1]:.2f}" if r.candidates else "-"
            for r in results
        ],
    )
    return table


def bench_text(results: Sequence[LLMBenchResult]) -> str:
    """The table as plain text (for logs and reports)."""
    from rich.console import Console

    console = Console(width=160, record=True, file=open(os.devnull, "w"))  # noqa: SIM115
    with contextlib.closing(console.file):
        console.print(bench_table(results))
        return console.export_text()


def bench_llm_command(
    backends: list[str] | None,
    k: int,
    console: Any,
    *,
    make: Callable[..., Backend] = make_backend,
) -> int:
    """``ialp bench llm``: run the bench on ``backends`` (``"llama-cpp:gemma3-270m"``,
    ``"openai"``...; None or empty: :func:`default_targets`) and print the table on
    ``console`` (a ``rich.console.Console``). Returns 0 when every target ran, 1 when one
    failed, 2 when there was nothing to run."""
    targets = backends if backends else default_targets()
    if not targets:
        console.print("no LLM backend to benchmark: install llama-cpp-python and a model package")
        return 2
    results = run_llm_bench(targets, k=k, make=make)
    console.print(bench_table(results))
    for r in results:
        for note in r.notes:
            console.print(f"{r.target}: {note}")
    return 1 if any(r.error for r in results) else 0
