from __future__ import annotations

import base64
import hashlib
import html
import json
import re
from pathlib import Path
from typing import Any

from ialp.view.page import render_trace_page, script_json, write_trace_page


def test_script_json_cannot_end_its_script_block() -> None:
    data = {"a": "</script><script>alert(1)</script>", "b": "x\u2028y\u2029z", "c": "<!-- &"}
    text = script_json(data)
    assert "<" not in text and ">" not in text and "&" not in text
    assert "\u2028" not in text and "\u2029" not in text
    assert json.loads(text) == data


def test_hostile_text_never_reaches_the_markup(
    tmp_path: Path, llm_trace: Path, hostile_text: str, hostile: Any
) -> None:
    text = hostile_text
    page = render_trace_page(hostile(llm_trace, tmp_path / "h.jsonl", text))
    # only the page's own two script elements, whatever the trace holds
    assert len(re.findall(r"<script", page, flags=re.I)) == 2
    assert len(re.findall(r"</script", page, flags=re.I)) == 2
    for bad in ("<img", "<svg", "<iframe", "\u2028", "\u2029"):
        assert bad not in page
    data = page.split('id="ialp-data">', 1)[1].split("</script>", 1)[0]
    assert json.loads(data)["header"]["instruction"] == text


def test_the_page_needs_nothing_from_outside(llm_trace: Path) -> None:
    page = render_trace_page(llm_trace)
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", page)
    assert "http://" not in page and "https://" not in page
    # the CSP allows exactly the inlined script, by its hash
    script = page.rsplit("<script>", 1)[1].split("</script>", 1)[0]
    digest = base64.b64encode(hashlib.sha256(script.encode()).digest()).decode()
    csp = html.unescape(page.split('http-equiv="Content-Security-Policy" content="')[1])
    assert csp.startswith(f"default-src 'none'; script-src 'sha256-{digest}';")


def test_write_beside_the_trace_by_default(tmp_path: Path, llm_trace: Path) -> None:
    src = tmp_path / "t.jsonl"
    src.write_bytes(llm_trace.read_bytes())
    assert write_trace_page(src) == tmp_path / "t.html"
    assert write_trace_page(src, tmp_path / "sub" / "p.html").is_file()
