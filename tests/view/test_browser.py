"""The viewer in a real headless Chromium (Debian's chromium, driven by Playwright).

Skipped only where no Chromium or no Playwright is installed on a developer's machine; under
CI=true a missing browser fails the run (scripts/install.sh installs both).
"""

from __future__ import annotations

import itertools
import json
import math
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from ialp.view import write_run_page, write_trace_page
from ialp.view.bench import synthetic_run
from ialp.view.browser import find_chromium, launch

pytestmark = pytest.mark.browser


def _missing(reason: str) -> None:
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(f"CI=true but {reason}: scripts/install.sh must install it")
    pytest.skip(reason)


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        _missing("playwright is not installed (pip install -e '.[view]')")
    exe = find_chromium()
    if exe is None:
        _missing("no Chromium installed (apt-get install chromium, or set IALP_CHROMIUM)")
    with sync_playwright() as p:
        b = launch(p, exe)
        yield b
        b.close()


class Page:
    """A tab on a file, recording console errors, page errors and dialogs."""

    def __init__(self, browser: Any, path: Path) -> None:
        self.page = browser.new_page(viewport={"width": 1400, "height": 1000})
        self.errors: list[str] = []
        self.dialogs: list[str] = []
        self.page.on("console", lambda m: self.errors.append(m.text) if m.type == "error" else 0)
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))

        def on_dialog(d: Any) -> None:
            self.dialogs.append(d.message)
            d.dismiss()

        self.page.on("dialog", on_dialog)
        self.page.goto(path.resolve().as_uri())
        self.page.wait_for_selector("body[data-ready='1']", timeout=15000)

    def close(self) -> None:
        self.page.close()


def _trace_steps(path: Path) -> list[dict]:
    recs = [json.loads(x) for x in path.read_text().splitlines() if x.strip()]
    return [r for r in recs if r["kind"] == "step"]


def test_loads_without_errors_and_shows_every_step(
    browser: Any, tmp_path: Path, llm_trace: Path, failures_trace: Path
) -> None:
    for trace in (llm_trace, failures_trace):
        page = write_trace_page(trace, tmp_path / f"{trace.stem}.html")
        tab = Page(browser, page)
        assert tab.errors == []
        assert tab.page.locator("#steps li").count() == len(_trace_steps(trace))
        assert "place_box" in tab.page.locator("header h1").inner_text()
        tab.close()


def test_clicking_a_step_shows_its_candidates_with_bars_that_follow_the_log_probabilities(
    browser: Any, tmp_path: Path, llm_trace: Path
) -> None:
    tab = Page(browser, write_trace_page(llm_trace, tmp_path / "p.html"))
    steps = _trace_steps(llm_trace)
    for i in (1, 3):
        tab.page.click(f"#steps li:nth-child({i + 1})")
        assert tab.page.locator("#step-title").inner_text().startswith(f"Step {i + 1}")
        want = steps[i]["decision"]["candidates"]
        rows = tab.page.locator("#candidates tr.cand")
        assert rows.count() == len(want)
        bars = tab.page.eval_on_selector_all(
            "#candidates .bar",
            "els => els.map(e => [Number(e.dataset.logprob), e.getBoundingClientRect().width])",
        )
        assert [b[0] for b in bars] == pytest.approx([c["logprob"] for c in want])
        by_lp = sorted(bars)
        assert all(w > 0 for _, w in bars)
        for (lp0, w0), (lp1, w1) in itertools.pairwise(by_lp):
            assert w1 > w0 if lp1 > lp0 + 1e-6 else math.isclose(w0, w1, abs_tol=0.5)
        chosen = tab.page.locator("#candidates tr.chosen .text").inner_text()
        assert chosen == steps[i]["decision"]["action"]
    assert tab.errors == []
    tab.close()


def test_keyboard_and_the_failed_steps_filter(
    browser: Any, tmp_path: Path, failures_trace: Path
) -> None:
    tab = Page(browser, write_trace_page(failures_trace, tmp_path / "f.html"))
    steps = _trace_steps(failures_trace)
    sel = "#steps li.sel"
    assert tab.page.locator(sel).get_attribute("data-step") == "1"
    tab.page.keyboard.press("ArrowDown")
    tab.page.keyboard.press("j")
    assert tab.page.locator(sel).get_attribute("data-step") == "3"
    tab.page.keyboard.press("End")
    assert tab.page.locator(sel).get_attribute("data-step") == str(len(steps))
    tab.page.check("#failed-only")
    failed = [str(s["step"]) for s in steps if not s["outcome"]["ok"]]
    assert failed, "the fixture has failed steps"
    shown = tab.page.eval_on_selector_all(
        "#steps li",
        "els => els.filter(e => e.getClientRects().length > 0).map(e => e.dataset.step)",
    )
    assert shown == failed  # the others are not drawn at all
    assert tab.page.locator("#step-count").inner_text().startswith(f"{len(failed)} of {len(steps)}")
    assert tab.page.locator(sel).get_attribute("data-step") == failed[0]
    badge = tab.page.locator("#step-title .badge").inner_text()
    assert badge == steps[int(failed[0]) - 1]["outcome"]["failure"]
    assert tab.errors == []
    tab.close()


def test_frames_appear_and_enlarge(browser: Any, sim_trace: Path) -> None:
    tab = Page(browser, write_trace_page(sim_trace))
    thumbs = tab.page.locator("#frames img.thumb")
    assert thumbs.count() == 3  # step 1: one observation, as RGB, depth and segmentation
    thumbs.first.scroll_into_view_if_needed()
    tab.page.wait_for_function(
        "() => [...document.querySelectorAll('#frames img')].every(i => i.naturalWidth > 0)"
    )
    assert tab.page.eval_on_selector("#frames img", "i => i.naturalWidth") == 320
    thumbs.first.click()
    assert tab.page.locator("#overlay.open img").is_visible()
    tab.page.keyboard.press("Escape")
    assert not tab.page.locator("#overlay.open").count()
    tab.page.click("#steps li:nth-child(2)")
    assert tab.page.locator("#frames img.thumb").count() == 6  # observation + scan
    assert tab.errors == []
    tab.close()


def test_a_trace_without_frames_shows_none(browser: Any, tmp_path: Path, llm_trace: Path) -> None:
    tab = Page(browser, write_trace_page(llm_trace, tmp_path / "n.html"))
    assert tab.page.locator("#frames").count() == 0
    tab.close()


def test_hostile_text_renders_as_text_and_runs_nothing(
    browser: Any, tmp_path: Path, llm_trace: Path, hostile_text: str, hostile: Any
) -> None:
    text = hostile_text
    trace = hostile(llm_trace, tmp_path / "h.jsonl", text)
    tab = Page(browser, write_trace_page(trace))
    tab.page.click("#steps li:nth-child(2)")
    tab.page.wait_for_timeout(200)
    assert tab.dialogs == []
    assert tab.page.evaluate("() => window.__pwned === undefined")
    assert tab.page.locator("img[src='x'], svg, iframe").count() == 0
    assert text.strip("\u2028\u2029") in tab.page.locator(".instruction").text_content()
    assert tab.page.locator("#candidates .text").first.text_content() == text
    assert tab.page.locator("#steps li .mono").first.text_content() == text
    assert tab.errors == []
    tab.close()


def test_a_run_lists_its_episodes_with_links(browser: Any, tmp_path: Path) -> None:
    run = synthetic_run(tmp_path / "run", 12, steps=3)
    write_trace_page(run / "traces" / "default-place_box-0.jsonl")
    page, _ = write_run_page(run)
    tab = Page(browser, page)
    rows = tab.page.locator("#episodes tbody tr")
    assert rows.count() == 12
    rows_data = [json.loads(x) for x in (run / "episodes.jsonl").read_text().splitlines()]
    tab.page.select_option("#outcome-filter", "fail")
    assert rows.count() == sum(not r["success"] for r in rows_data)
    tab.page.select_option("#outcome-filter", "all")
    link = tab.page.locator("#episodes tbody tr:first-child a")
    assert link.inner_text() == "page"
    link.click()
    tab.page.wait_for_selector("body[data-ready='1']")
    assert tab.page.locator("#steps li").count() == 3
    assert tab.errors == []
    tab.close()
