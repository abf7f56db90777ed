"""The LLM benchmark (ialp.bench.llm): figures, table, command."""

from __future__ import annotations

import io

import pytest
from rich.console import Console

from conftest import needs_llama
from ialp.bench.llm import (
    BENCH_TASK,
    action_grammar_text,
    bench_llm_command,
    bench_table,
    bench_text,
    default_targets,
    known_actions,
    planner_prompt,
    run_llm_bench,
)
from ialp.errors import BackendUnavailable
from ialp.llm.scripted import ScriptedBackend


def _scripted_make(name, **kw):
    if name == "broken":
        raise BackendUnavailable("broken backend: pip install nothing")
    acts = known_actions()
    return ScriptedBackend(lambda prompt, n: [acts[i % 5] for i in range(n)], model="s")


def test_planner_prompt_is_the_planners_own_over_the_room_task():
    from ialp.pddl.writer import write_problem
    from ialp.planner.examples import worked_examples
    from ialp.planner.prompts import PlannerPrompt
    from ialp.tasks import get_task

    task = get_task(BENCH_TASK)
    expected = PlannerPrompt(task.domain, "compact", tuple(worked_examples(task.name, 2))).step(
        task.instruction,
        "none yet",
        write_problem(task.domain, task.objects, task.init, task.goal, name="current"),
    )
    assert planner_prompt(0) == expected
    system, user = expected
    assert "(domain room)" in system.content and "(:action insert" in system.content
    assert all(o.name in user.content for o in task.objects)  # all 14 objects
    assert planner_prompt(1)[0] == system  # the stable prefix does not change between steps
    step1 = planner_prompt(1)[1]
    assert step1 != user and "(move drawer) succeeded" in step1.content
    acts = known_actions()
    assert len(acts) == len(set(acts)) == 20
    assert "(scan drawer)" in acts  # at the drawer: the gate-passing actions come first
    assert "pill_box" in action_grammar_text() and "root" in action_grammar_text()


def test_bench_figures_and_errors_with_a_double():
    results = run_llm_bench(["scripted", "broken"], k=4, make=_scripted_make)
    ok, broken = results
    assert ok.error is None and ok.k == 4 and len(ok.candidates) == 4
    assert ok.candidates == tuple(sorted(ok.candidates, key=lambda t: -t[1]))
    assert ok.k_cold_s is not None and ok.score_s is not None and ok.load_s is not None
    assert "no cache control" in ok.notes[0]
    assert broken.error and "pip install nothing" in broken.error
    text = bench_text(results)
    assert "score 20 known actions" in text and "4 candidates, cold" in text
    assert bench_table(results).columns[1].header == "scripted"


def test_command_return_codes():
    console = Console(file=io.StringIO(), width=140)
    assert bench_llm_command(["scripted"], 2, console, make=_scripted_make) == 0
    assert bench_llm_command(["scripted", "broken"], 2, console, make=_scripted_make) == 1
    assert "2 candidates" in console.file.getvalue()


def test_default_targets():
    targets = default_targets({})
    assert "scripted" not in " ".join(targets) and "openai" not in targets
    assert "openai" in default_targets({"IALP_LLM_BASE_URL": "http://127.0.0.1:1/v1"})


@pytest.mark.integration
@needs_llama
def test_bench_runs_on_the_embedded_model():
    (r,) = run_llm_bench(["llama-cpp:smollm2-135m"], k=4)
    assert r.error is None, r.error
    assert 2100 <= r.prompt_tokens <= 2700  # the planner prompt of the room task, 14 objects
    assert r.cached_share > 0.8 and r.k_cached_s < r.k_cold_s
    assert len(r.candidates) == 4 and all(c[0].startswith("(") for c in r.candidates)
    assert r.rss_mib < 1024
