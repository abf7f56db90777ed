"""``ialp view``, ``ialp report`` and ``ialp bench view``: looking at episodes (registered by
:mod:`ialp.cli`; see docs/view.md)."""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from rich.console import Console
from rich.table import Table

from ialp.errors import ConfigError

__all__ = ["register"]


def cmd_view(args: argparse.Namespace, out: Console) -> int:
    from ialp.view import write_run_page, write_trace_page

    target = Path(args.path)
    if target.is_dir():
        if args.frames:
            raise ConfigError("--frames is for one trace; a run folder's traces use their own")
        page, pages = write_run_page(target, args.out, pages=args.pages)
        if pages:
            out.print(f"{pages} episode pages written beside their traces")
        out.print(f"run listing: {page}")
        return 0
    if not target.is_file():
        raise ConfigError(f"no trace file or run folder {target}")
    if args.pages:
        raise ConfigError("--pages is for a run folder")
    page = write_trace_page(target, args.out, frames=args.frames, embed_frames=not args.link_frames)
    out.print(f"episode page: {page}")
    return 0


def cmd_report(args: argparse.Namespace, out: Console) -> int:
    from ialp.view.report import make_report

    with out.status(f"reading {args.run_dir} and drawing the figures..."):
        rep = make_report(args.run_dir, args.out)
    for p in rep.files:
        out.print(str(p))
    out.print(f"{len(rep.files)} files in {rep.out}")
    return 0


def cmd_bench_view(args: argparse.Namespace, out: Console) -> int:
    from ialp.view.bench import bench_view

    with tempfile.TemporaryDirectory(prefix="ialp-bench-view-") as tmp:
        work = Path(args.keep) if args.keep else Path(tmp)
        with out.status(
            f"writing a {args.steps}-step trace and a {args.episodes}-episode run, timing them"
        ):
            figs = bench_view(
                work, steps=args.steps, episodes=args.episodes, browser=not args.no_browser
            )
    table = Table(title="Viewer (synthetic trace and run, see ialp.view.bench)")
    for col in ("figure", "value", "unit", "target", "note"):
        table.add_column(col)
    for f in figs:
        value = "-" if f.value is None else f"{f.value:.3f}"
        table.add_row(f.figure, value, f.unit, f.target, f.note)
    out.print(table)
    return 0


def register(sub: argparse._SubParsersAction, bsub: argparse._SubParsersAction) -> None:
    s = sub.add_parser(
        "view",
        help="an episode's trace, or a benchmark run's episodes, as one self-contained HTML page",
    )
    s.add_argument("path", help="a trace (.jsonl) or a run folder (e.g. runs/bench/episodes)")
    s.add_argument("-o", "--out", help="page to write (default: TRACE.html, or RUN_DIR/index.html)")
    s.add_argument(
        "--frames", help="folder of the camera frames (default: TRACE-frames/ when it exists)"
    )
    s.add_argument(
        "--link-frames",
        action="store_true",
        help="refer to the frame files instead of inlining them (a smaller page that needs them)",
    )
    s.add_argument(
        "--pages", action="store_true", help="run folder: also write each trace's own page"
    )
    s.set_defaults(func=cmd_view)

    s = sub.add_parser(
        "report", help="the paper's figures and tables from a run folder (PNG, SVG, Markdown)"
    )
    s.add_argument("run_dir", help="folder of benchmark outputs and traces (e.g. runs/bench)")
    s.add_argument("-o", "--out", help="output folder (default: RUN_DIR/report)")
    s.set_defaults(func=cmd_report)

    b = bsub.add_parser("view", help="how fast a long trace and a large run open in the viewer")
    b.add_argument("--steps", type=int, default=1000, help="steps of the trace (default 1000)")
    b.add_argument("--episodes", type=int, default=500, help="episodes of the run (default 500)")
    b.add_argument("--no-browser", action="store_true", help="time only the Python side")
    b.add_argument("--keep", metavar="DIR", help="write the synthetic inputs and pages to DIR")
    b.set_defaults(func=cmd_bench_view)
