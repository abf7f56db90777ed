"""Looking at episodes: a self-contained HTML page of a trace (:mod:`ialp.view.page`), the
episodes of a benchmark run (:mod:`ialp.view.runs`), the paper's figures and tables rebuilt
from traces and benchmark outputs (:mod:`ialp.view.report`) and the compact console lines of
``ialp run`` (:mod:`ialp.view.console`). See ``docs/view.md``."""

from __future__ import annotations

from ialp.view.episode import load_episode
from ialp.view.page import render_trace_page, write_trace_page
from ialp.view.runs import render_run_page, write_run_page

__all__ = [
    "load_episode",
    "render_run_page",
    "render_trace_page",
    "write_run_page",
    "write_trace_page",
]
