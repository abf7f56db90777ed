"""Faults of the OpenAI-compatible backend, against real HTTP servers started here.

A stdlib ``http.server`` on 127.0.0.1 answers with scripted statuses (429, 5xx, slow answers,
answers without log-probabilities); a closed port gives "connection refused".
"""

from __future__ import annotations

import logging
import time

import pytest
from conftest import Reply, chat_body, free_port

from ialp.errors import BackendError, BackendUnavailable
from ialp.llm import Message
from ialp.llm.openai_compat import OpenAIBackend

CHAT = (Message("user", "Next action?"),)
FAST = {"retry_base_s": 0.01, "retry_max_s": 0.05}


def _backend(url: str, **kw) -> OpenAIBackend:
    return OpenAIBackend(base_url=url, model="test-model", **{**FAST, **kw})


def test_retries_429_and_5xx_then_succeeds(endpoint, no_api_key):
    ep = endpoint(
        [
            Reply(429, {"error": {"message": "slow down"}}),
            Reply(500, {"error": {"message": "boom"}}),
            Reply(503),
            Reply(200, chat_body("(scan robot)")),
        ]
    )
    b = _backend(ep.base_url, max_retries=3)
    (c,) = b.generate(CHAT)
    assert c.text == "(scan robot)" and c.complete
    assert c.logprob == pytest.approx(-0.25 * len(c.tokens))
    assert len(ep.requests) == 4


def test_gives_up_with_one_error_naming_the_endpoint(endpoint, no_api_key):
    ep = endpoint([Reply(502)] * 5)
    b = _backend(ep.base_url, max_retries=2)
    with pytest.raises(BackendError) as info:
        b.generate(CHAT)
    msg = str(info.value)
    assert ep.base_url in msg and "after 3 tries" in msg and "HTTP 502" in msg
    assert len(ep.requests) == 3


def test_backoff_is_exponential_and_bounded(endpoint, no_api_key):
    ep = endpoint([Reply(500)] * 4)
    b = _backend(ep.base_url, max_retries=3, retry_base_s=0.05, retry_max_s=0.12)
    t0 = time.perf_counter()
    with pytest.raises(BackendError):
        b.generate(CHAT)
    waited = time.perf_counter() - t0
    assert 0.05 + 0.1 + 0.12 <= waited < 2.0  # 0.05, 0.10, then capped at 0.12


def test_retry_after_header_is_honoured(endpoint, no_api_key):
    ep = endpoint([Reply(429, headers={"retry-after": "0.2"}), Reply(200, chat_body())])
    b = _backend(ep.base_url, max_retries=1, retry_base_s=0.0, retry_max_s=1.0)
    t0 = time.perf_counter()
    b.generate(CHAT)
    assert time.perf_counter() - t0 >= 0.2


def test_client_errors_are_not_retried(endpoint, no_api_key):
    ep = endpoint([Reply(404, {"error": {"message": "model 'x' not found"}})])
    b = _backend(ep.base_url, max_retries=3)
    with pytest.raises(BackendError, match=r"refused the request.*HTTP 404.*not found"):
        b.generate(CHAT)
    assert len(ep.requests) == 1


def test_connection_refused(no_api_key):
    url = f"http://127.0.0.1:{free_port()}/v1"  # nothing listens there
    b = _backend(url, max_retries=2)
    with pytest.raises(BackendError, match=r"failed after 3 tries: connection failed") as info:
        b.generate(CHAT)
    assert url in str(info.value)


def test_timeout_is_retried_then_reported(endpoint, no_api_key):
    ep = endpoint([Reply(200, chat_body(), delay_s=1.0), Reply(200, chat_body("(stop robot)"))])
    b = _backend(ep.base_url, timeout_s=0.3, max_retries=1)
    (c,) = b.generate(CHAT)
    assert c.text == "(stop robot)"
    ep2 = endpoint([Reply(200, chat_body(), delay_s=1.0)] * 2)
    with pytest.raises(BackendError, match=r"no answer within 0.3 s"):
        _backend(ep2.base_url, timeout_s=0.3, max_retries=1).generate(CHAT)


def test_missing_logprobs_is_an_error_unless_allowed(endpoint, no_api_key):
    ep = endpoint([Reply(200, chat_body(logprobs=False))] * 2)
    with pytest.raises(BackendError, match="no token log-probabilities.*--logits_all true"):
        _backend(ep.base_url).generate(CHAT)
    (c,) = _backend(ep.base_url, require_logprobs=False).generate(CHAT)
    assert c.tokens == () and c.logprob != c.logprob  # NaN


def test_short_n_is_completed_with_more_calls(endpoint, no_api_key):
    ep = endpoint([Reply(200, chat_body(f"(scan robot{i})")) for i in range(4)])
    b = _backend(ep.base_url)
    out = b.generate(CHAT, n=3, seed=5)
    assert [c.text for c in out] == ["(scan robot0)", "(scan robot1)", "(scan robot2)"]
    ns = [r["body"]["n"] for r in ep.requests]
    seeds = [r["body"]["seed"] for r in ep.requests]
    assert ns == [3, 1, 1]  # after the short answer it asks for one at a time
    assert seeds[0] == 5 and len(set(seeds)) == 3


def test_empty_and_cut_off_answers_are_flagged(endpoint, no_api_key):
    body = chat_body("(move robot")
    body["choices"][0]["finish_reason"] = "length"
    ep = endpoint([Reply(200, body), Reply(200, chat_body(""))])
    b = _backend(ep.base_url)
    (cut,) = b.generate(CHAT, max_tokens=3)
    assert cut.finish_reason == "length" and not cut.complete
    (empty,) = b.generate(CHAT)
    assert empty.issue == "empty answer"


def test_api_key_is_sent_but_never_shown(endpoint, monkeypatch, caplog):
    secret = "sk-test-SECRET-123456"
    monkeypatch.setenv("IALP_TEST_KEY", secret)
    ep = endpoint([Reply(500), Reply(200, chat_body()), Reply(401, {"error": {"message": "no"}})])
    caplog.set_level(logging.DEBUG)
    b = _backend(ep.base_url, api_key_env="IALP_TEST_KEY", max_retries=1)
    (c,) = b.generate(CHAT)
    assert ep.requests[0]["auth"] == f"Bearer {secret}"
    with pytest.raises(BackendError) as info:
        b.generate(CHAT)
    shown = [repr(b), str(b.options), str(c.to_dict()), str(info.value), caplog.text]
    assert all(secret not in s for s in shown)


def test_openai_without_key_is_unavailable(no_api_key):
    with pytest.raises(BackendUnavailable, match="set the environment variable OPENAI_API_KEY"):
        OpenAIBackend(model="gpt-4o")


def test_chat_prefix_cannot_be_scored(endpoint, no_api_key):
    ep = endpoint([])
    with pytest.raises(BackendError, match="cannot score a chat prefix"):
        _backend(ep.base_url).score(CHAT, ["(scan robot)"])
    with pytest.raises(BackendError, match="cannot constrain to a grammar"):
        _backend(ep.base_url).generate(CHAT, grammar='root ::= "a"')
    assert ep.requests == []


def test_echo_refused_means_cannot_score(endpoint, no_api_key):
    ep = endpoint([Reply(400, {"error": {"message": "echo is not supported with logprobs"}})])
    with pytest.raises(BackendError, match=r"cannot score.*echo is not supported"):
        _backend(ep.base_url).score("Next action:", [" (scan robot)"])


def test_images_are_sent_as_data_urls(endpoint, no_api_key):
    ep = endpoint([Reply(200, chat_body("yes"))])
    b = _backend(ep.base_url)
    b.generate((Message("user", "Is the drawer open?", image=b"\x89PNG fake"),))
    content = ep.requests[0]["body"]["messages"][0]["content"]
    assert content[0] == {"type": "text", "text": "Is the drawer open?"}
    assert content[1]["image_url"]["url"].startswith("data:image/png;base64,")
