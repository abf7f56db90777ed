"""A trace read into what the viewer shows: the episode's header and result, and per step the
decision (candidates, verdicts), the facts with their sources, the goal, the believed state's
change since the previous step, timings, tokens and the camera frames saved beside the trace.

Everything here is data (plain dicts and lists, JSON-able); nothing is HTML. Untrusted text
(instructions, object names, model outputs) is passed on as it is: the page escapes it.
"""

from __future__ import annotations

import base64
import json
import re
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from ialp.errors import IalpError
from ialp.trace import read_trace

__all__ = [
    "FRAME_FILE",
    "frames_folder",
    "init_atoms",
    "load_episode",
    "problem_goal",
    "resolve_trace",
]

#: The file names :func:`ialp.sim.report.save_frames` writes: ``NNN-stepSS-WHAT-KIND.png``.
FRAME_FILE = re.compile(r"^(\d+)-step(\d+)-(.+)-(rgb|depth|seg)\.png$")

_EVIDENCE_CHARS = 400


_PAREN = re.compile(r"[()]")
_FLAT = re.compile(r"\([^()]*\)")


def _section(problem: str, key: str) -> str | None:
    """The text of the balanced ``(KEY ...)`` block of a PDDL problem, or ``None``."""
    start = problem.find(f"({key}")
    if start < 0:
        return None
    depth = 0
    for m in _PAREN.finditer(problem, start):
        depth += 1 if m.group() == "(" else -1
        if depth == 0:
            return problem[start : m.end()]
    return None


def _children(block: str) -> list[str]:
    """The top-level parenthesised children of ``(head child child ...)``, whitespace collapsed."""
    out: list[str] = []
    depth = 0
    begin = -1
    for i, ch in enumerate(block):
        if ch == "(":
            depth += 1
            if depth == 2:
                begin = i
        elif ch == ")":
            if depth == 2 and begin >= 0:
                out.append(" ".join(block[begin : i + 1].split()))
                begin = -1
            depth -= 1
    return out


def init_atoms(problem: str) -> list[str]:
    """The atoms of a PDDL problem's ``:init`` (its believed state), in their order."""
    block = _section(problem or "", ":init")
    if block is None:
        return []
    inner = block[len("(:init") : -1]
    if "(not" in inner or "(=" in inner:  # not flat atoms: take the slow, general way
        return _children(block)
    return [" ".join(a.split()) for a in _FLAT.findall(inner)]


def problem_goal(problem: str) -> str:
    """The ``:goal`` of a PDDL problem, without the ``(:goal ...)`` wrapper ('' if none)."""
    block = _section(problem or "", ":goal")
    if block is None:
        return ""
    inner = block[len("(:goal") : -1].strip()
    return " ".join(inner.split())


def resolve_trace(trace: str, near: Path) -> Path | None:
    """The file a row's ``trace`` names: as written (relative to the current folder), or
    relative to ``near`` (the folder of the ``episodes.jsonl`` naming it), or any tail of its
    path under ``near`` (a run folder moved or read from elsewhere); ``None`` when none is."""
    if not trace:
        return None
    p = Path(trace)
    candidates = [p, near / p, *(near / Path(*p.parts[i:]) for i in range(1, len(p.parts)))]
    return next((c for c in candidates if c.is_file()), None)


def frames_folder(trace: Path) -> Path:
    """Where ``--save-frames`` puts the images of ``trace``: ``STEM-frames/`` beside it."""
    return trace.with_name(f"{trace.stem}-frames")


def _frames_by_step(folder: Path, *, embed: bool, base: Path | None) -> dict[int, list[dict]]:
    """Frames of a folder per trace step. A world's frame counter is the number of actions
    executed: ``stepSS-observe`` is what the robot saw when it chose step SS+1, any other
    capture (``scan X``, ``obstacle``) was taken while step SS's action ran."""
    groups: dict[tuple[int, int, str], dict[str, str]] = {}
    if not folder.is_dir():
        return {}
    for p in sorted(folder.iterdir()):
        m = FRAME_FILE.match(p.name)
        if not m:
            continue
        index, world_step, what, kind = int(m[1]), int(m[2]), m[3].replace("_", " "), m[4]
        if embed:
            src = "data:image/png;base64," + base64.b64encode(p.read_bytes()).decode("ascii")
        else:
            src = (p if base is None else Path(_relative(p, base))).as_posix()
        groups.setdefault((index, world_step, what), {})[kind] = src
    out: dict[int, list[dict]] = {}
    for (index, world_step, what), kinds in sorted(groups.items()):
        step = world_step + 1 if what == "observe" else world_step
        out.setdefault(step, []).append({"index": index, "what": what, **kinds})
    return out


def _relative(p: Path, base: Path) -> str:
    import os

    return os.path.relpath(p.resolve(), base.resolve())


def _num(x: Any) -> float | None:
    return float(x) if isinstance(x, int | float) and not isinstance(x, bool) else None


def _clip(obj: Any, n: int = _EVIDENCE_CHARS) -> str:
    text = obj if isinstance(obj, str) else json.dumps(obj, ensure_ascii=False, sort_keys=True)
    return text if len(text) <= n else text[: n - 1] + "…"


def _candidates(decision: Mapping[str, Any]) -> list[dict[str, Any]]:
    chosen = decision.get("action")
    out = []
    marked = False
    for c in decision.get("candidates") or []:
        comps = c.get("components") or {}
        is_chosen = not marked and c.get("action") == chosen and c.get("verdict") in ("ok", None)
        marked = marked or is_chosen
        out.append(
            {
                "text": str(c.get("text", "")),
                "action": c.get("action"),
                "lp": _num(c.get("logprob")),
                "prob": _num(c.get("prob")),
                "n": int(c.get("n_tokens") or 0),
                "origin": c.get("origin"),
                "round": c.get("round"),
                "verdict": str(c.get("verdict", "")),
                "reason": str(c.get("reason", "") or ""),
                "score": _num(c.get("score")),
                "h": _num(comps.get("h")),
                "components": {k: _num(v) for k, v in comps.items()},
                "chosen": is_chosen,
            }
        )
    return out


_SMALL = frozenset({int, float, bool, type(None)})


def _scalar(v: Any) -> bool:
    return v is None or isinstance(v, str | int | float | bool)


def _evidence(ev: Any) -> Any:
    """A fact's evidence, kept small: its scalar fields (long strings cut) and short lists of
    scalars; anything nested is summarised by its size (the trace keeps it whole)."""
    if not isinstance(ev, Mapping):
        return {} if ev is None else _clip(ev, 120)
    if all(type(v) in _SMALL or (type(v) is str and len(v) <= 120) for v in ev.values()):
        return ev  # the common case: flat, short fields
    out: dict[str, Any] = {}
    for k, v in ev.items():
        if isinstance(v, str):
            out[k] = v if len(v) <= 120 else v[:119] + "…"
        elif _scalar(v) or (isinstance(v, list) and len(v) <= 8 and all(_scalar(x) for x in v)):
            out[k] = v
        else:
            out[k] = f"({type(v).__name__} of {len(v) if hasattr(v, '__len__') else '?'})"
    return out


def _facts(facts: Iterable[Mapping[str, Any]]) -> list[list[Any]]:
    out = []
    for f in facts:
        conf = f.get("confidence")
        out.append(
            [
                str(f.get("atom", "")),
                bool(f.get("value")),
                str(f.get("source", "")),
                conf if type(conf) in (float, int) else None,
                _evidence(f.get("evidence")),
            ]
        )
    return out


def _augment(aug: Mapping[str, Any]) -> dict[str, Any]:
    """What the augmentation did this step, without the raw token lists."""
    out: dict[str, Any] = {}
    for k in ("relations", "goal", "faithful", "setup_reused", "overridden", "seconds"):
        if k in aug:
            out[k] = aug[k]
    if objs := aug.get("objects"):
        out["objects"] = [str(o) for o in objs]
    setup = aug.get("setup") or {}
    if setup:
        ext = setup.get("extraction") or {}
        out["extraction"] = _clip(ext.get("objects") if "objects" in ext else ext.get("text", ""))
        if ext.get("error"):
            out["extraction_error"] = str(ext["error"])
        out["matches"] = _clip(setup.get("matches", ""), 600)
    gs = aug.get("goal_selection") or {}
    if gs:
        out["goal_method"] = gs.get("method")
        out["goal_candidates"] = [
            {
                "text": str(c.get("text", "")),
                "english": str(c.get("english", "")),
                "lp": _num(c.get("logprob")),
                "rank": _num(c.get(c.get("rank_by", ""), c.get("rank"))),
                "rank_by": c.get("rank_by"),
            }
            for c in (gs.get("candidates") or [])[:8]
        ]
    return out


def _step(
    rec: Mapping[str, Any], prev_init: list[str], frames: list[dict]
) -> tuple[dict[str, Any], list[str]]:
    dec = rec.get("decision") or {}
    out = rec.get("outcome") or {}
    problem = str(rec.get("problem") or dec.get("problem") or "")
    init = init_atoms(problem)
    before, now = set(prev_init), set(init)
    aug = rec.get("augment") or {}
    obs = rec.get("observation") or {}
    return {
        "n": int(rec.get("step", 0)),
        "action": str(dec.get("action", "")),
        "reason": str(dec.get("reason", "") or ""),
        "rounds": dec.get("rounds"),
        "ok": bool(out.get("ok", False)),
        "failure": str(out.get("failure", "") or ""),
        "about": [str(a) for a in out.get("about") or []],
        "outcome": str(out.get("reason", "") or ""),
        "durations": {k: _num(v) for k, v in (out.get("durations") or {}).items()},
        "modelled": bool(out.get("modelled", False)),
        "candidates": _candidates(dec),
        "facts": _facts(rec.get("facts") or []),
        "goal": str(aug.get("goal") or problem_goal(problem)),
        "problem": problem,
        "added": [a for a in init if a not in before],
        "removed": [a for a in prev_init if a not in now],
        "timings": {k: _num(v) for k, v in (rec.get("timings") or {}).items()},
        "tokens": {k: v for k, v in (rec.get("tokens") or {}).items() if isinstance(v, int)},
        "llm_calls": int(rec.get("llm_calls") or 0),
        "augment": _augment(aug),
        "pose": obs.get("robot_pose"),
        "privileged": _clip(rec.get("privileged") or {}, 800),
        "frames": frames,
    }, init


def load_episode(
    path: str | Path, *, frames: str | Path | None = None, embed_frames: bool = True
) -> dict[str, Any]:
    """The viewer's data of the trace at ``path``.

    ``frames`` is the folder of saved camera images (default: ``STEM-frames/`` beside the
    trace, when it exists). ``embed_frames`` inlines them as data URIs (a page that needs no
    other file); otherwise they are referenced relative to the trace's folder.
    """
    p = Path(path)
    if not p.is_file():
        raise IalpError(f"no trace file {p}")
    header: dict[str, Any] = {}
    result: dict[str, Any] | None = None
    raw_steps: list[dict[str, Any]] = []
    for rec in read_trace(p):
        if not isinstance(rec, dict):
            raise IalpError(f"{p}: a line is not a JSON object")
        kind = rec.get("kind")
        if kind == "episode":
            header = rec
        elif kind == "step":
            raw_steps.append(rec)
        elif kind == "result":
            result = rec
    if not header and not raw_steps:
        raise IalpError(
            f"{p} is not an ialp trace: no 'episode' header and no 'step' lines (see docs/trace.md)"
        )
    folder = Path(frames) if frames is not None else frames_folder(p)
    if frames is not None and not folder.is_dir():
        raise IalpError(f"--frames: no folder {folder}")
    by_step = _frames_by_step(folder, embed=embed_frames, base=p.parent)
    steps = []
    prev: list[str] = []
    for rec in raw_steps:
        step, prev = _step(rec, prev, by_step.get(int(rec.get("step", 0)), []))
        steps.append(step)
    header_out = {
        k: header.get(k)
        for k in ("task", "instruction", "world", "seed", "max_steps", "planner", "llm", "schema")
        if k in header
    }
    res_out = None
    if result is not None:
        res_out = {
            k: result.get(k)
            for k in (
                "success",
                "goal_reached",
                "ended_by",
                "steps",
                "llm_calls",
                "prompt_tokens",
                "cached_tokens",
                "completion_tokens",
                "planning_s",
                "durations",
                "failed_skills",
            )
            if k in result
        }
    return {
        "source": p.name,
        "header": header_out,
        "result": res_out,
        "steps": steps,
        "frames_found": sum(len(v) for v in by_step.values()),
    }
