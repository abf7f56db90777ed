from __future__ import annotations

from pathlib import Path

import pytest

from ialp.cli import main

DATA = Path(__file__).parent / "view" / "data"


def test_view_a_trace_and_a_run(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "p.html"
    assert main(["view", str(DATA / "place_box-llm.jsonl"), "-o", str(out)]) == 0
    assert out.read_text().startswith("<!DOCTYPE html>")
    run = tmp_path / "run"
    run.mkdir()
    (run / "a.jsonl").write_bytes((DATA / "place_box-failures.jsonl").read_bytes())
    assert main(["view", str(run), "--pages"]) == 0
    assert (run / "index.html").is_file() and (run / "a.html").is_file()
    assert "run listing:" in capsys.readouterr().out


def test_view_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["view", str(tmp_path / "nothing.jsonl")]) == 2
    assert "no trace file or run folder" in " ".join(capsys.readouterr().err.split())
    assert main(["view", str(tmp_path), "--frames", str(tmp_path)]) == 2
    assert main(["view", str(DATA / "place_box-llm.jsonl"), "--pages"]) == 2
    assert main(["report", str(tmp_path)]) == 2
    assert "holds no benchmark output" in " ".join(capsys.readouterr().err.split())


def test_report_and_bench_view(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    run = tmp_path / "run"
    run.mkdir()
    (run / "t.jsonl").write_bytes((DATA / "place_box-llm.jsonl").read_bytes())
    assert main(["report", str(run), "-o", str(tmp_path / "rep")]) == 0
    assert (tmp_path / "rep" / "token-probs-run.png").is_file()
    assert main(["bench", "view", "--steps", "20", "--episodes", "5", "--no-browser"]) == 0
    text = capsys.readouterr().out
    assert "20-step trace" in text and "5 episodes" in text


def test_run_has_a_detail_flag(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["run", "--help"])
    assert "--detail" in capsys.readouterr().out
