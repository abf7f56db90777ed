"""The README's first two commands are the ones a newcomer runs: check they work."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def first_commands() -> list[str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    block = re.search(r"```(?:bash|sh)\n(.*?)```", text, flags=re.S)
    assert block, "the README must open with a bash block of commands"
    lines = [ln.split("  #")[0].strip() for ln in block.group(1).splitlines()]
    return [ln for ln in lines if ln and not ln.startswith("#")]


def test_readme_opens_with_install_and_run_then_test():
    install_run, test = first_commands()[:2]
    assert install_run.startswith("bash scripts/install.sh && ")
    assert re.match(r"\s*(\S*/)?ialp run \S+", install_run.split("&&", 1)[1])
    assert test == "bash scripts/test.sh"
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert "scripts/test.sh" in ci
    for script in ("scripts/install.sh", "scripts/test.sh"):
        assert (ROOT / script).is_file()


@pytest.mark.integration
def test_readme_main_job_runs_a_whole_task(tmp_path):
    install_run = first_commands()[0]
    job = install_run.split("&&", 1)[1].strip().split()
    assert job[0].endswith("ialp")
    exe = Path(sys.executable).with_name("ialp")
    trace = tmp_path / "trace.jsonl"
    proc = subprocess.run(
        [str(exe), *job[1:], "--trace", str(trace)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert "Traceback" not in proc.stderr, proc.stderr
    assert proc.returncode == 0, f"the main job's episode failed:\n{proc.stdout}\n{proc.stderr}"
    assert "SUCCESS" in proc.stdout and "trace:" in proc.stdout
    lines = trace.read_text().splitlines()
    assert '"kind": "episode"' in lines[0] and '"kind": "result"' in lines[-1]
    result = json.loads(lines[-1])
    assert result["success"] and result["goal_reached"] and result["ended_by"] == "stop"
