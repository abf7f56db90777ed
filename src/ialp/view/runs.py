"""The episodes of a benchmark run on one page: every ``episodes.jsonl`` under the run's
folder (``ialp bench episodes``) and every trace file in it, with their outcomes and a link to
each episode's page (or to its trace when no page was made yet).

Listing reads only what it needs: the rows of ``episodes.jsonl``, and of a trace file only its
first line (the header) and its last (the result).
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path
from typing import Any

from ialp.errors import IalpError
from ialp.view.episode import resolve_trace
from ialp.view.page import page_html, write_trace_page

__all__ = ["collect_run", "render_run_page", "write_run_page"]

_SEED_IN_NAME = re.compile(r"-(\d+)\.jsonl$")


def _first_last_line(p: Path) -> tuple[str, str]:
    with p.open("rb") as fh:
        first = fh.readline()
        fh.seek(0, os.SEEK_END)
        size = fh.tell()
        back = min(size, 1 << 16)
        fh.seek(size - back)
        tail = fh.read().rstrip(b"\n").rsplit(b"\n", 1)[-1]
    return first.decode("utf-8", "replace"), tail.decode("utf-8", "replace")


def _trace_summary(p: Path) -> dict[str, Any] | None:
    """Header and result of a trace file, or ``None`` when the file is not a trace."""
    try:
        first, last = _first_last_line(p)
        head = json.loads(first)
    except (OSError, json.JSONDecodeError, UnicodeDecodeError):
        return None
    if not isinstance(head, dict) or head.get("kind") != "episode":
        return None
    try:
        res = json.loads(last)
    except json.JSONDecodeError:
        res = {}
    if not isinstance(res, dict) or res.get("kind") != "result":
        res = {}
    return {
        "task": head.get("task"),
        "seed": head.get("seed"),
        "success": bool(res.get("success", False)),
        "ended_by": res.get("ended_by", "interrupted") if res else "interrupted",
        "steps": res.get("steps"),
        "failed_skills": res.get("failed_skills"),
        "llm_calls": res.get("llm_calls"),
        "planning_s": res.get("planning_s"),
        "planner": head.get("planner") or p.parent.name,
        "model": head.get("llm") or "-",
        "mode": "trace",
        "trace": str(p),
    }


def collect_run(run_dir: str | Path) -> tuple[list[dict[str, Any]], list[str]]:
    """The episodes of a run folder (rows of every ``episodes.jsonl``, then the trace files
    no row names) and the files they came from."""
    root = Path(run_dir)
    if not root.is_dir():
        raise IalpError(f"no run folder {root} (give the folder `ialp bench episodes` wrote)")
    rows: list[dict[str, Any]] = []
    sources: list[str] = []
    named: set[Path] = set()
    for ep in sorted(root.rglob("episodes.jsonl")):
        sources.append(str(ep.relative_to(root)))
        for i, line in enumerate(ep.read_text(encoding="utf-8").splitlines(), 1):
            if not line.strip():
                continue
            try:
                rec = json.loads(line)
            except json.JSONDecodeError:
                raise IalpError(f"{ep}:{i}: not a JSON line") from None
            trace = resolve_trace(str(rec.get("trace") or ""), ep.parent)
            if trace is not None:
                named.add(trace.resolve())
            m = _SEED_IN_NAME.search(str(rec.get("trace") or ""))
            rows.append(
                {
                    "task": rec.get("task"),
                    "seed": int(m[1]) if m else rec.get("seed"),
                    "success": bool(rec.get("success", False)),
                    "ended_by": rec.get("ended_by"),
                    "steps": rec.get("steps"),
                    "failed_skills": rec.get("failed_skills"),
                    "llm_calls": rec.get("llm_calls"),
                    "planning_s": rec.get("planning_s"),
                    "planner": rec.get("planner"),
                    "model": rec.get("model"),
                    "mode": rec.get("mode"),
                    "trace": "" if trace is None else str(trace),
                }
            )
    for p in sorted(root.rglob("*.jsonl")):
        if p.name in ("episodes.jsonl", "outcomes.jsonl", "goals.jsonl"):
            continue
        if p.resolve() in named:
            continue
        summary = _trace_summary(p)
        if summary is not None:
            rows.append(summary)
    return rows, sources


def _link(row: dict[str, Any], page_dir: Path) -> tuple[str, str]:
    if not row["trace"]:
        return "", ""
    trace = Path(row["trace"])
    page = trace.with_suffix(".html")
    target, text = (page, "page") if page.is_file() else (trace, "trace (jsonl)")
    return Path(os.path.relpath(target.resolve(), page_dir.resolve())).as_posix(), text


def render_run_page(run_dir: str | Path, *, page_dir: str | Path | None = None) -> str:
    """The listing page of ``run_dir``; links are relative to ``page_dir`` (default: the run)."""
    root = Path(run_dir)
    rows, sources = collect_run(root)
    where = Path(page_dir) if page_dir is not None else root
    for r in rows:
        r["link"], r["link_text"] = _link(r, where)
        r.pop("trace")
    data = {"kind": "run", "title": str(root), "sources": sources, "episodes": rows}
    return page_html(f"ialp · run {root}", data)


def write_run_page(
    run_dir: str | Path, out: str | Path | None = None, *, pages: bool = False
) -> tuple[Path, int]:
    """Write the listing of ``run_dir`` to ``out`` (default ``RUN_DIR/index.html``); with
    ``pages`` first write each trace's own page beside it. Returns the page and how many
    trace pages were written."""
    root = Path(run_dir)
    dest = Path(out) if out is not None else root / "index.html"
    written = 0
    if pages:
        rows, _ = collect_run(root)
        for r in rows:
            if r["trace"]:
                write_trace_page(r["trace"])
                written += 1
    text = render_run_page(root, page_dir=dest.parent)
    try:
        dest.parent.mkdir(parents=True, exist_ok=True)
        dest.write_text(text, encoding="utf-8")
    except OSError as e:
        raise IalpError(f"cannot write {dest}: {e.strerror or e}") from None
    return dest, written
