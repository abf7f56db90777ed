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
    with pytest.raises(BackendError, match=r"no token log-probabilities.*--logits_all true"):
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


def _completion_body(prompt_tokens, values, generated=("x",)):
    """A /completions answer with echo: ``prompt_tokens`` then ``generated``."""
    tokens = [*prompt_tokens, *generated]
    offsets, at = [], 0
    for t in tokens:
        offsets.append(at)
        at += len(t)
    return {
        "id": "cmpl-test",
        "object": "text_completion",
        "created": 0,
        "model": "test-model",
        "choices": [
            {
                "index": 0,
                "text": "".join(tokens),
                "logprobs": {
                    "tokens": list(prompt_tokens),
                    "token_logprobs": list(values),
                    "text_offset": offsets[: len(prompt_tokens)],
                    "top_logprobs": None,
                },
                "finish_reason": "length",
            }
        ],
        "usage": {"prompt_tokens": len(prompt_tokens), "completion_tokens": 1, "total_tokens": 9},
    }


def test_echo_scoring_sums_the_continuation_tokens(endpoint, no_api_key):
    probe1 = ["The", " robot", " moves", " to", " the"]
    probe2 = ["Plan:\n1. open the door\n2."]
    ep = endpoint(
        [
            # alignment check: a greedy token after each probe, then its echo agrees
            Reply(200, _completion_body([], [], generated=(" kitchen",))),
            Reply(200, _completion_body([*probe1, " kitchen"], [None, -1, -2, -1, -1, -0.7])),
            Reply(200, _completion_body([], [], generated=(" close",))),
            Reply(200, _completion_body([*probe2, " close"], [None, -1.2])),
            # the scored text: "Next:" + " (scan robot)"
            Reply(
                200,
                _completion_body(
                    ["Next", ":", " (", "scan", " robot", ")"], [None, -2, -0.5, -1.5, -0.25, -0.1]
                ),
            ),
        ]
    )
    for reply in (ep.replies[0], ep.replies[2]):  # generation answers carry their own token
        choice = reply.body["choices"][0]
        choice["logprobs"] = {
            "tokens": [choice["text"]],
            "token_logprobs": [-0.7 if reply is ep.replies[0] else -1.2],
            "text_offset": [0],
            "top_logprobs": None,
        }
    (s,) = _backend(ep.base_url).score("Next:", [" (scan robot)"])
    assert [t.token for t in s.tokens] == [" (", "scan", " robot", ")"]
    assert s.logprob == pytest.approx(-0.5 - 1.5 - 0.25 - 0.1)
    assert s.prefix_tokens == 2
    bodies = [r["body"] for r in ep.requests]
    assert bodies[-1]["echo"] is True and bodies[-1]["max_tokens"] == 1
    assert bodies[-1]["prompt"] == "Next: (scan robot)"


def test_misaligned_echo_is_refused(endpoint, no_api_key):
    gen = _completion_body([], [], generated=(" kitchen",))
    gen["choices"][0]["logprobs"] = {
        "tokens": [" kitchen"],
        "token_logprobs": [-0.7],
        "text_offset": [0],
        "top_logprobs": None,
    }
    probe = ["The", " robot", " moves", " to", " the", " kitchen"]
    shifted = _completion_body(probe, [-3, -1, -2, -1, -1, -9.0])  # not the sampled -0.7
    ep = endpoint([Reply(200, gen), Reply(200, shifted)])
    b = _backend(ep.base_url)
    for _ in range(2):  # the verdict is remembered: no more requests the second time
        with pytest.raises(BackendError, match="echo log-probabilities do not belong"):
            b.score("Next:", [" (scan robot)"])
    assert len(ep.requests) == 2


def test_images_are_sent_as_data_urls(endpoint, no_api_key):
    ep = endpoint([Reply(200, chat_body("yes"))])
    b = _backend(ep.base_url)
    b.generate((Message("user", "Is the drawer open?", image=b"\x89PNG fake"),))
    content = ep.requests[0]["body"]["messages"][0]["content"]
    assert content[0] == {"type": "text", "text": "Is the drawer open?"}
    assert content[1]["image_url"]["url"].startswith("data:image/png;base64,")
