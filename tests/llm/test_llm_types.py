"""Values of the LLM layer: completions, scores, messages."""

from __future__ import annotations

import math

import pytest

from ialp.errors import BackendError, ConfigError
from ialp.llm import (
    Completion,
    IncompleteCompletion,
    Message,
    Scored,
    TokenLogprob,
    require_complete,
)
from ialp.llm.types import as_chat


def _completion(text: str = "(scan robot)", finish: str = "stop", n: int = 2) -> Completion:
    tokens = tuple(TokenLogprob(f"t{i}", -0.5) for i in range(n))
    return Completion(
        text=text,
        tokens=tokens,
        logprob=-0.5 * n,
        finish_reason=finish,
        prompt_tokens=10,
        cached_tokens=7,
        completion_tokens=n,
        backend="scripted",
        model="m",
    )


def test_complete_answer_has_no_issue():
    c = _completion()
    assert c.complete and c.issue is None
    assert c.evaluated_tokens == 3
    assert c.mean_logprob == pytest.approx(-0.5)
    assert require_complete(c) is c


def test_cut_off_answer_is_reported_and_refused():
    c = _completion(finish="length", n=4)
    assert not c.complete
    assert "cut off" in c.issue and "4 tokens" in c.issue
    with pytest.raises(IncompleteCompletion, match="cut off") as info:
        require_complete(c, "planner action")
    assert isinstance(info.value, BackendError)
    assert info.value.completion is c
    assert "planner action" in str(info.value)


def test_empty_answer_is_reported():
    c = _completion(text="  \n", n=1)
    assert not c.complete and c.issue == "empty answer"
    with pytest.raises(IncompleteCompletion, match="empty answer"):
        require_complete(c)


def test_unknown_finish_reason_is_refused():
    with pytest.raises(ConfigError, match=r"finish reason 'tool_calls'.*accepted: stop, length"):
        _completion(finish="tool_calls")


def test_round_trip_through_dict():
    c = _completion(finish="length")
    d = c.to_dict()
    assert d["complete"] is False and d["tokens"][0] == {"token": "t0", "logprob": -0.5}
    assert Completion.from_dict(d) == c
    s = Scored("(x)", -1.5, (TokenLogprob("(", -1.0), TokenLogprob("x)", -0.5)), 12, 12, 0.1)
    assert Scored.from_dict(s.to_dict()) == s
    assert s.n_tokens == 2 and s.mean_logprob == pytest.approx(-0.75)
    assert Scored("(x)", 0.0, ()).mean_logprob == -math.inf


def test_message_checks_role_and_hides_image_bytes():
    with pytest.raises(ConfigError, match=r"role 'robot'.*accepted: system, user, assistant"):
        Message("robot", "hi")  # type: ignore[arg-type]
    m = Message("user", "what is on the table?", image=b"\x89PNG" + b"0" * 1000)
    assert "1004 bytes" in repr(m) and "PNG" not in repr(m)


def test_chat_must_not_end_with_assistant_turn():
    with pytest.raises(ConfigError, match="must not end with an assistant message"):
        as_chat((Message("user", "a"), Message("assistant", "b")))
    with pytest.raises(ConfigError, match="at least one message"):
        as_chat(())
    with pytest.raises(ConfigError, match=r"sequence of ialp.llm.Message"):
        as_chat(("hello",))  # type: ignore[arg-type]
