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

The planner prompt is a chat: a system turn (role, rules, a PDDL room domain with
move/scan/grasp/place) and a user turn (the instruction, the PDDL problem with 14 objects and
the current state, the last action); about 1,500 tokens. The parts that stay the same from
step to step come first, the way a planner prompt should be laid out for the prefix cache.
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
    "bench_llm_command",
    "bench_table",
    "default_targets",
    "planner_prompt",
    "run_llm_bench",
]

log = logging.getLogger(__name__)

#: Printed targets for the default embedded model on a 2-core CPU (not enforced).
TARGETS = {"k_cached_s": 1.5, "score_s": 1.0, "rss_mib": 1024.0}

SYSTEM = """\
You are the task planner of a mobile robot with one arm that works in a flat. At every step \
you get the planning domain, the current problem and the user's instruction, and you answer \
with exactly one ground action: the single next step the robot should execute now.

How to answer:
- Write the action as a PDDL term on one line, for example (move robot hallway kitchen). Use \
only action names from the domain and object names from the problem, with the parameters in \
the order the domain declares them. Do not explain, do not list several actions.
- An action is executable only if every one of its preconditions holds in the current state. \
Facts that are missing from :init are false. Prefer an executable action that brings the \
goal closer; never repeat an action that has just failed.
- The state is perceived, not assumed: an item can only be grasped once it has been detected \
by a scan of the room it is in, and it must be reachable from where the robot stands.
- Rooms are connected as listed by the connected facts; the robot moves between adjacent \
rooms only.
- When the goal holds, the task is finished.

Where the facts come from, so that you know how far to trust them:
- robot-in and connected come from the map and the robot's own odometry; they are reliable.
- item-on and furniture-in were stated by the user or seen earlier; an item may have been \
moved since, which a new scan will reveal.
- detected is set by the open-vocabulary segmenter on the latest camera frames of a scan.
- reachable and graspable come from the grasp planner on the point cloud of the item; they \
can turn false after the robot moves, in which case scanning again or approaching helps.
- placeable means a flat, free area large enough for the held item was found on the surface.

The domain:
(define (domain flat-rooms)
  (:requirements :strips :typing :negative-preconditions)
  (:types
    room furniture - place
    item
    robot)
  (:predicates
    (robot-in ?r - robot ?room - room)        ; the robot stands in a room
    (connected ?a - room ?b - room)           ; the robot can drive from a to b
    (furniture-in ?f - furniture ?room - room); a piece of furniture belongs to a room
    (item-on ?i - item ?f - furniture)        ; an item lies on a piece of furniture
    (scanned ?room - room)                    ; the camera has looked around the room
    (detected ?i - item)                      ; the segmenter found the item in a frame
    (reachable ?i - item)                     ; a grasp pose is inside the arm's workspace
    (graspable ?i - item)                     ; a grasp candidate falls on the item's mask
    (placeable ?f - furniture)                ; a free top surface was found on the furniture
    (holding ?r - robot ?i - item)            ; the gripper holds the item
    (hand-free ?r - robot))                   ; the gripper is empty

  ;; drive to an adjacent room
  (:action move
    :parameters (?r - robot ?from - room ?to - room)
    :precondition (and (robot-in ?r ?from) (connected ?from ?to))
    :effect (and (robot-in ?r ?to) (not (robot-in ?r ?from))))

  ;; turn the head camera around the room and run detection on every frame
  (:action scan
    :parameters (?r - robot ?room - room)
    :precondition (and (robot-in ?r ?room) (not (scanned ?room)))
    :effect (and (scanned ?room)))

  ;; pick an item up from a piece of furniture in the current room
  (:action grasp
    :parameters (?r - robot ?i - item ?f - furniture ?room - room)
    :precondition (and (robot-in ?r ?room) (furniture-in ?f ?room) (item-on ?i ?f)
                       (detected ?i) (reachable ?i) (graspable ?i) (hand-free ?r))
    :effect (and (holding ?r ?i) (not (hand-free ?r)) (not (item-on ?i ?f))))

  ;; put the held item down on a piece of furniture in the current room
  (:action place
    :parameters (?r - robot ?i - item ?f - furniture ?room - room)
    :precondition (and (robot-in ?r ?room) (furniture-in ?f ?room) (holding ?r ?i)
                       (placeable ?f))
    :effect (and (item-on ?i ?f) (hand-free ?r) (not (holding ?r ?i)))))

Two examples of good answers:
- The robot is in the hallway, the mug is on the kitchen counter and the kitchen has not been \
scanned yet. Answer: (move robot hallway kitchen)
- The robot is in the kitchen, which has been scanned; the mug is detected, reachable and \
graspable and the gripper is free. Answer: (grasp robot mug counter kitchen)
"""

PROBLEM_HEAD = """\
(define (problem bring-pillbox)
  (:domain flat-rooms)
  (:objects
    robot - robot
    hallway kitchen living_room bedroom - room
    counter dining_table sofa coffee_table nightstand wardrobe - furniture
    pillbox water_bottle book - item)
  (:init
    (connected hallway kitchen) (connected kitchen hallway)
    (connected hallway living_room) (connected living_room hallway)
    (connected hallway bedroom) (connected bedroom hallway)
    (furniture-in counter kitchen) (furniture-in dining_table kitchen)
    (furniture-in sofa living_room) (furniture-in coffee_table living_room)
    (furniture-in nightstand bedroom) (furniture-in wardrobe bedroom)
    (item-on pillbox nightstand) (item-on water_bottle counter) (item-on book coffee_table)
    (placeable coffee_table) (placeable dining_table)
    (hand-free robot)
"""

STEP_STATE = (
    """\
    (robot-in robot hallway))
  (:goal (and (item-on pillbox coffee_table))))
""",
    """\
    (robot-in robot bedroom))
  (:goal (and (item-on pillbox coffee_table))))
""",
)

INSTRUCTION = (
    "Instruction: my pills are somewhere in the bedroom; please bring the pillbox to the "
    "coffee table in the living room so I can take them after dinner."
)
LAST_ACTION = (
    "Last action: none (first step).",
    "Last action: (move robot hallway bedroom) - succeeded.",
)

ACTIONS_GBNF = r"""
root ::= "(" act ")"
act ::= (
    "move robot " room " " room
  | "scan robot " room
  | "grasp robot " item " " furn " " room
  | "place robot " item " " furn " " room)
room ::= "hallway" | "kitchen" | "living_room" | "bedroom"
furn ::= "counter" | "dining_table" | "sofa" | "coffee_table" | "nightstand" | "wardrobe"
item ::= "pillbox" | "water_bottle" | "book"
"""

KNOWN_ACTIONS = (
    "(move robot bedroom hallway)",
    "(move robot hallway kitchen)",
    "(move robot hallway living_room)",
    "(move robot kitchen hallway)",
    "(move robot living_room hallway)",
    "(scan robot bedroom)",
    "(scan robot kitchen)",
    "(scan robot living_room)",
    "(grasp robot pillbox nightstand bedroom)",
    "(grasp robot book coffee_table living_room)",
    "(grasp robot water_bottle counter kitchen)",
    "(grasp robot pillbox wardrobe bedroom)",
    "(place robot pillbox coffee_table living_room)",
    "(place robot pillbox nightstand bedroom)",
    "(place robot pillbox dining_table kitchen)",
    "(place robot book sofa living_room)",
    "(place robot water_bottle coffee_table living_room)",
    "(move robot bedroom kitchen)",
    "(scan robot hallway)",
    "(grasp robot book nightstand bedroom)",
)


def planner_prompt(step: int = 0) -> tuple[Message, ...]:
    """The benchmark's planner chat at step 0 (start) or 1 (after moving to the bedroom)."""
    if step not in (0, 1):
        raise ValueError("step is 0 or 1")
    # what does not change between steps comes first, so that a step only evaluates the
    # state that changed and what follows it
    user = (
        INSTRUCTION
        + "\n\nThe problem, with the current state in :init:\n"
        + PROBLEM_HEAD
        + STEP_STATE[step]
        + "\n"
        + LAST_ACTION[step]
        + "\nNext action?"
    )
    return (Message("system", SYSTEM), Message("user", user))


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
    score_n: int = len(KNOWN_ACTIONS)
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
        # prompt throughput from an empty cache
        if clear is not None:
            clear()
        else:
            notes.append("no cache control: the endpoint may cache across calls")
        scored, t_prompt = _timed(lambda: backend.score(step0, [KNOWN_ACTIONS[0]]))
        prompt_tokens = scored[0].prefix_tokens or None
        prompt_tok_s = prompt_tokens / t_prompt if prompt_tokens else None
        # K candidates, cold then at the next step (stable prefix cached)
        if clear is not None:
            clear()
        gen = dict(n=k, max_tokens=24, temperature=1.0, grammar=ACTIONS_GBNF, seed=seed)
        _, k_cold = _timed(lambda: backend.generate(step0, **gen))
        cands, k_cached = _timed(lambda: backend.generate(step1, **gen))
        c0 = cands[0]
        cached_share = c0.cached_tokens / c0.prompt_tokens if c0.prompt_tokens else None
        # scoring 20 known actions after the cached prompt
        _, score_s = _timed(lambda: backend.score(step1, list(KNOWN_ACTIONS)))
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
    table = Table(title=f"LLM backends (K={k} candidates, planner prompt of ~1,500 tokens)")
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
