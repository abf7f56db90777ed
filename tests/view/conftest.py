"""Traces for the viewer's tests: real ones made by `ialp run` (tests/view/data/, see its
README), and hostile ones derived from them."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

DATA = Path(__file__).parent / "data"

#: Untrusted text that must render as text and run nothing.
HOSTILE = (
    "<img src=x onerror=alert(1)>",
    "</script><script>window.__pwned=1;alert(2)</script>",
    "\u2028</SCRIPT ><svg onload=alert(3)>\u2029",
    "\"'><iframe src=javascript:alert(4)>&amp;",
)


def _lines(path: Path) -> list[dict]:
    return [json.loads(x) for x in path.read_text(encoding="utf-8").splitlines() if x.strip()]


def write_lines(path: Path, recs: list[dict]) -> Path:
    path.write_text("".join(json.dumps(r, ensure_ascii=False) + "\n" for r in recs), "utf-8")
    return path


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    """A test that takes ``hostile_text`` runs once with each string of :data:`HOSTILE`."""
    if "hostile_text" in metafunc.fixturenames:
        metafunc.parametrize("hostile_text", HOSTILE)


@pytest.fixture
def hostile() -> object:
    """``hostile(src, dest, text)``: a copy of a trace carrying ``text`` everywhere."""
    return _hostile_trace


def _hostile_trace(src: Path, dest: Path, text: str) -> Path:
    """``src`` with the instruction, the task, object names, candidate texts, reasons, fact
    atoms and the problem all replaced by ``text`` (or carrying it)."""
    recs = _lines(src)
    for r in recs:
        if r["kind"] == "episode":
            r["instruction"] = text
            r["task"] = text
            r["llm"] = text
        elif r["kind"] == "step":
            r["decision"]["action"] = text
            r["decision"]["reason"] = text
            for c in r["decision"]["candidates"]:
                c["text"] = text
                c["reason"] = text
            for f in r["facts"]:
                f["atom"] = f"({text} {f['atom']})"
                f["source"] = "llm:" + text
            r["problem"] = r["problem"].replace("(:init", f"(:init\n        ({text})")
            r["augment"]["goal"] = text
            r["outcome"]["reason"] = text
            r["outcome"]["failure"] = text
            r["privileged"] = {"why": text}
    return write_lines(dest, recs)


@pytest.fixture
def llm_trace() -> Path:
    return DATA / "place_box-llm.jsonl"


@pytest.fixture
def failures_trace() -> Path:
    return DATA / "place_box-failures.jsonl"


@pytest.fixture
def paper_trace() -> Path:
    return DATA / "place_box-paper.jsonl"


@pytest.fixture
def sim_trace(tmp_path: Path) -> Path:
    """The simulated room's trace with the frames `--save-frames` wrote beside it."""
    shutil.copy(DATA / "place_box-sim.jsonl", tmp_path / "pb.jsonl")
    shutil.copytree(DATA / "place_box-sim-frames", tmp_path / "pb-frames")
    return tmp_path / "pb.jsonl"
