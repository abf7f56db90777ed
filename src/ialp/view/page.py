"""The self-contained HTML page of one trace: its data as inline JSON, the viewer's CSS and
JavaScript inlined from the package (``ialp/view/static/``); nothing is fetched.

Safety: every string of the trace is untrusted (instructions, object names, model outputs).
The data is embedded with :func:`script_json` (``<``, ``>``, ``&``, U+2028 and U+2029 written
as JSON escapes, so no ``</script>`` can end the block) and the JavaScript puts text into the
page with ``textContent`` only. A Content-Security-Policy allows only the page's own script
(by its hash), inline styles and images inlined as data URIs or beside the page, and no
network at all.
"""

from __future__ import annotations

import base64
import hashlib
import html
import json
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any

from ialp.errors import IalpError
from ialp.view.episode import load_episode

__all__ = ["page_html", "render_trace_page", "script_json", "write_trace_page"]

_JSON_ESCAPES = {
    "<": "\\u003c",
    ">": "\\u003e",
    "&": "\\u0026",
    "\u2028": "\\u2028",
    "\u2029": "\\u2029",
}


def script_json(data: Any) -> str:
    """``data`` as JSON that is safe inside ``<script type="application/json">``."""
    text = json.dumps(data, ensure_ascii=False, separators=(",", ":"), allow_nan=False)
    for ch, esc in _JSON_ESCAPES.items():
        text = text.replace(ch, esc)
    return text


@cache
def _static(name: str) -> str:
    return resources.files("ialp.view").joinpath("static", name).read_text(encoding="utf-8")


def _csp(script: str) -> str:
    digest = base64.b64encode(hashlib.sha256(script.encode("utf-8")).digest()).decode("ascii")
    return (
        "default-src 'none'; "
        f"script-src 'sha256-{digest}'; "
        "style-src 'unsafe-inline'; "
        "img-src data: file: 'self'; "
        "base-uri 'none'; form-action 'none'"
    )


def page_html(title: str, data: dict[str, Any]) -> str:
    """A whole page: ``title`` (escaped) and ``data`` rendered by the viewer's script."""
    script = _static("viewer.js")
    return (
        '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f'<meta http-equiv="Content-Security-Policy" content="{html.escape(_csp(script))}">\n'
        '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        '<meta name="generator" content="ialp view">\n'
        f"<title>{html.escape(' '.join(title.split()))}</title>\n"
        f"<style>\n{_static('viewer.css')}</style>\n</head>\n<body>\n"
        f'<script type="application/json" id="ialp-data">{script_json(data)}</script>\n'
        "<noscript>This page needs JavaScript to show the trace.</noscript>\n"
        f"<script>{script}</script>\n</body>\n</html>\n"
    )


def render_trace_page(
    trace: str | Path, *, frames: str | Path | None = None, embed_frames: bool = True
) -> str:
    """The HTML page of the trace at ``trace`` (see :func:`ialp.view.episode.load_episode`)."""
    data = load_episode(trace, frames=frames, embed_frames=embed_frames)
    data["kind"] = "episode"
    head = data["header"]
    title = f"ialp · {head.get('task') or data['source']}"
    if head.get("instruction"):
        title += f" · {head['instruction']}"
    return page_html(title, data)


def write_trace_page(
    trace: str | Path,
    out: str | Path | None = None,
    *,
    frames: str | Path | None = None,
    embed_frames: bool = True,
) -> Path:
    """Write the page of ``trace`` to ``out`` (default: the trace's path with ``.html``)."""
    src = Path(trace)
    dest = Path(out) if out is not None else src.with_suffix(".html")
    text = render_trace_page(src, frames=frames, embed_frames=embed_frames)
    try:
        dest.parent.mkdir(parents=True, exist_ok=True)
        dest.write_text(text, encoding="utf-8")
    except OSError as e:
        raise IalpError(f"cannot write {dest}: {e.strerror or e}") from None
    return dest
