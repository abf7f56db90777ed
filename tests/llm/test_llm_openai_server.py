"""The OpenAI-compatible backend against a real local ``python -m llama_cpp.server``."""

from __future__ import annotations

import re

import pytest

from conftest import needs_llama
from ialp.errors import BackendError
from ialp.llm import Message, make_backend
from ialp.llm.openai_compat import OpenAIBackend

pytestmark = [pytest.mark.integration, needs_llama]

CHAT = (
    Message("system", "Answer with one PDDL action, e.g. (move robot kitchen)."),
    Message("user", "The cup is in the kitchen. Next action?"),
)
RAW = "A robot plan to fetch a cup:\n1. (move robot kitchen)\n2. "
GRAMMAR = r"""
root ::= "(" ("move" | "scan") " robot " ("kitchen" | "hallway") ")"
"""


def _backend(server, **kw) -> OpenAIBackend:
    return OpenAIBackend(
        base_url=server.base_url,
        model="smollm2",
        api_key_env="IALP_TEST_NO_KEY",
        retry_base_s=0.01,
        **kw,
    )


def test_chat_with_n_fills_in_missing_choices(llama_server):
    b = _backend(llama_server)
    out = b.generate(CHAT, n=3, max_tokens=12, temperature=1.0, stop=["\n"], seed=7)
    assert len(out) == 3  # the server answers n=3 with one choice; the backend made more calls
    for c in out:
        assert c.tokens and c.logprob == pytest.approx(sum(t.logprob for t in c.tokens))
        assert all(t.logprob <= 0 for t in c.tokens)
        assert c.prompt_tokens > 10 and c.finish_reason in ("stop", "length")
    again = b.generate(CHAT, n=3, max_tokens=12, temperature=1.0, stop=["\n"], seed=7)
    assert [c.text for c in again] == [c.text for c in out]  # seeded, extra seeds derived
    b.close()


def test_raw_prompt_and_echo_check(llama_server, smollm2):
    b = _backend(llama_server)
    out = b.generate(RAW, n=2, max_tokens=8, temperature=0.0, stop=["\n"])
    assert len(out) == 2 and all(c.tokens and c.text.strip() for c in out)
    # the same model embedded gives the same greedy answer and nearly the same values
    (local,) = smollm2.generate(RAW, max_tokens=8, temperature=0.0, stop=["\n"])
    assert local.text == out[0].text
    assert local.logprob == pytest.approx(out[0].logprob, abs=0.5)
    # llama_cpp.server 0.3.x shifts echoed log-probabilities by one token: the backend
    # notices and refuses to score rather than return wrong numbers
    with pytest.raises(BackendError, match="cannot score: its echo log-probabilities do not"):
        b.score(RAW, ["(scan robot kitchen)"])
    with pytest.raises(BackendError, match="cannot score a chat prefix"):
        b.score(CHAT, ["(scan robot kitchen)"])


def test_grammar_through_the_request_body(llama_server):
    b = _backend(llama_server, grammar_field="grammar")
    out = b.generate(CHAT, n=2, max_tokens=12, grammar=GRAMMAR, seed=3)
    pattern = re.compile(r"\((move|scan) robot (kitchen|hallway)\)")
    assert all(pattern.fullmatch(c.text) for c in out), [c.text for c in out]


def test_made_from_environment(llama_server, monkeypatch):
    monkeypatch.setenv("IALP_LLM_BACKEND", "openai")
    monkeypatch.setenv("IALP_LLM_BASE_URL", llama_server.base_url)
    monkeypatch.setenv("IALP_LLM_MODEL", "smollm2")
    b = make_backend()
    assert isinstance(b, OpenAIBackend) and b.endpoint == llama_server.base_url
    assert b.generate(CHAT, max_tokens=4, seed=1)[0].tokens
