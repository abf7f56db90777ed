"""The backend contract (ialp.llm.base), checked on every backend that runs offline."""

from __future__ import annotations

import pytest

from conftest import needs_llama
from ialp.llm import Backend, Message
from ialp.llm.scripted import ScriptedBackend

CHAT = (
    Message("system", "Answer with one action such as (move robot kitchen)."),
    Message("user", "The cup is in the kitchen. Next action?"),
)
CHOICES = ["(move robot kitchen)", "(scan robot kitchen)", "(grasp robot cup)"]


@pytest.fixture(
    params=[
        "scripted",
        pytest.param("llama-cpp", marks=[pytest.mark.integration, needs_llama]),
    ]
)
def backend(request) -> Backend:
    if request.param == "scripted":
        return ScriptedBackend(lambda prompt, n: [CHOICES[i % 3] for i in range(n)])
    return request.getfixturevalue("smollm2")


def test_generate_returns_n_complete_answers_with_logprobs(backend):
    out = backend.generate(CHAT, n=3, max_tokens=24, stop=["\n"], seed=1)
    assert len(out) == 3
    for c in out:
        assert c.finish_reason in ("stop", "length")
        assert c.logprob == pytest.approx(sum(t.logprob for t in c.tokens))
        assert c.prompt_tokens > 0 and 0 <= c.cached_tokens <= c.prompt_tokens
        assert c.latency_s >= 0 and c.backend == backend.name and c.model == backend.model
        assert c.complete == (c.issue is None)


def test_choices_are_ranked_by_score(backend):
    ranked = backend.generate(CHAT, choices=CHOICES, n=3)
    scored = {s.text: s.logprob for s in backend.score(CHAT, CHOICES)}
    assert [c.text for c in ranked] == sorted(CHOICES, key=lambda t: -scored[t])
    assert [c.logprob for c in ranked] == sorted((c.logprob for c in ranked), reverse=True)


def test_score_keeps_order_and_counts(backend):
    before = backend.stats()
    out = backend.score(CHAT, list(reversed(CHOICES)))
    assert [s.text for s in out] == list(reversed(CHOICES))
    assert all(s.logprob < 0 and s.n_tokens > 0 for s in out)
    after = backend.stats()
    assert after.calls == before.calls + 1
    assert after.scored_tokens - before.scored_tokens == sum(s.n_tokens for s in out)


def test_seeded_generation_repeats(backend):
    a = backend.generate(CHAT, n=2, max_tokens=12, seed=9)
    b = backend.generate(CHAT, n=2, max_tokens=12, seed=9)
    assert [(c.text, c.logprob) for c in a] == [(c.text, c.logprob) for c in b]
