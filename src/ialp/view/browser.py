"""A real headless Chromium for the viewer's checks and timings: the system's browser
(Debian's ``chromium`` package, or ``IALP_CHROMIUM``), driven by Playwright — Playwright's own
browser downloads are never used."""

from __future__ import annotations

import os
import shutil
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ialp.errors import ConfigError

__all__ = ["PageLoad", "find_chromium", "launch", "open_page"]

_NAMES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")


def find_chromium() -> str | None:
    """The path of a Chromium to drive: ``IALP_CHROMIUM`` when set, else the first of
    chromium, chromium-browser, google-chrome on ``PATH``; ``None`` when there is none."""
    env = os.environ.get("IALP_CHROMIUM")
    if env:
        return env if Path(env).is_file() else None
    for name in _NAMES:
        found = shutil.which(name)
        if found:
            return found
    return None


def launch(playwright: Any, executable: str | None = None) -> Any:
    """A headless Chromium from the system (raises ConfigError when there is none)."""
    exe = executable or find_chromium()
    if exe is None:
        raise ConfigError(
            "no Chromium found: install Debian's chromium package (scripts/install.sh does) "
            "or set IALP_CHROMIUM to a Chromium binary"
        )
    # --no-sandbox: containers (CI, root) have no user namespaces for Chromium's sandbox
    return playwright.chromium.launch(
        executable_path=exe, headless=True, args=["--no-sandbox", "--disable-gpu"]
    )


@dataclass(frozen=True)
class PageLoad:
    seconds: float
    errors: tuple[str, ...] = field(default_factory=tuple)


def open_page(browser: Any, page_file: Path, *, timeout_s: float = 30.0) -> PageLoad:
    """Open ``page_file`` in a new tab and wait until the viewer has drawn it
    (``body[data-ready]``); the seconds from navigation to drawn, and console errors."""
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    errors: list[str] = []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    t0 = time.perf_counter()
    page.goto(page_file.resolve().as_uri())
    page.wait_for_selector("body[data-ready='1']", timeout=timeout_s * 1000)
    seconds = time.perf_counter() - t0
    page.close()
    return PageLoad(seconds, tuple(errors))
