from __future__ import annotations

import json

import pytest

from ialp.errors import IalpError
from ialp.trace import TraceWriter, read_trace


def test_lines_are_flushed_as_written_and_cleaned(tmp_path):
    p = tmp_path / "t" / "trace.jsonl"
    w = TraceWriter(p)
    w.write({"kind": "episode", "x": float("inf"), "t": (1, 2), "api_key": "sk-secret"})
    # readable before close: a crash after this line loses nothing
    rec = json.loads(p.read_text().splitlines()[0])
    assert rec == {"kind": "episode", "x": None, "t": [1, 2], "api_key": "<redacted>"}
    w.close()
    with pytest.raises(IalpError, match="closed"):
        w.write({})


def test_a_torn_last_line_is_skipped_but_a_torn_middle_is_an_error(tmp_path):
    p = tmp_path / "trace.jsonl"
    p.write_text('{"a": 1}\n{"b": 2}\n{"c": ')
    assert list(read_trace(p)) == [{"a": 1}, {"b": 2}]
    p.write_text('{"a": 1}\n{"b": \n{"c": 3}\n')
    with pytest.raises(IalpError, match=":2: not a JSON line"):
        list(read_trace(p))
