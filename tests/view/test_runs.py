from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from ialp.errors import IalpError
from ialp.view.bench import synthetic_run, synthetic_trace
from ialp.view.runs import collect_run, render_run_page, write_run_page


def test_rows_of_episodes_jsonl_and_the_traces_no_row_names(tmp_path: Path) -> None:
    run = synthetic_run(tmp_path / "run", 7, steps=2)
    loose = tmp_path / "run" / "more" / "x-3.jsonl"
    loose.parent.mkdir()
    shutil.copy(Path(__file__).parent / "data" / "place_box-failures.jsonl", loose)
    cut = tmp_path / "run" / "more" / "cut.jsonl"
    lines = loose.read_text().splitlines()
    cut.write_text("\n".join(lines[:2]) + "\n")  # interrupted: no result line
    (tmp_path / "run" / "more" / "outcomes.jsonl").write_text('{"config": "x"}\n')
    rows, sources = collect_run(run)
    assert sources == ["episodes.jsonl"]
    assert len(rows) == 9
    named = [r for r in rows if r["mode"] == "default"]
    assert len(named) == 7 and all(Path(r["trace"]).is_file() for r in named)
    assert [r["seed"] for r in named] == list(range(7))
    by_name = {Path(r["trace"]).name: r for r in rows if r["mode"] == "trace"}
    assert by_name["x-3.jsonl"]["success"] is True
    assert by_name["x-3.jsonl"]["steps"] == json.loads(lines[-1])["steps"]
    assert by_name["cut.jsonl"]["ended_by"] == "interrupted"


def test_links_go_to_a_page_when_there_is_one(tmp_path: Path) -> None:
    run = synthetic_run(tmp_path / "run", 3, steps=2)
    page, written = write_run_page(run, pages=True)
    assert written == 3 and page == run / "index.html"
    data = json.loads(page.read_text().split('id="ialp-data">', 1)[1].split("</script>", 1)[0])
    assert [e["link"] for e in data["episodes"]] == [
        f"traces/default-{t}-{i}.html"
        for i, t in enumerate(("place_box", "take_jacket", "take_pillbox"))
    ]
    (run / "traces" / "default-place_box-0.html").unlink()
    html = render_run_page(run)
    assert "traces/default-place_box-0.jsonl" in html


def test_a_missing_folder_says_so(tmp_path: Path) -> None:
    with pytest.raises(IalpError, match="no run folder"):
        collect_run(tmp_path / "none")
    bad = tmp_path / "r"
    bad.mkdir()
    (bad / "episodes.jsonl").write_text("{not json\n")
    with pytest.raises(IalpError, match=r"episodes\.jsonl:1: not a JSON line"):
        collect_run(bad)


def test_the_synthetic_trace_is_a_trace(tmp_path: Path) -> None:
    from ialp.view.episode import load_episode

    ep = load_episode(synthetic_trace(tmp_path / "s.jsonl", 25))
    assert len(ep["steps"]) == 25
    assert all(len(s["candidates"]) == 4 for s in ep["steps"])
    assert any(not s["ok"] for s in ep["steps"])
