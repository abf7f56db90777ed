"""The scripted test double honours the backend contract it claims to."""

from __future__ import annotations

import pytest

from ialp.errors import BackendError, ConfigError
from ialp.llm import Backend, Message
from ialp.llm.scripted import ScriptedBackend, scripted_tokens

CHAT = (Message("system", "You plan."), Message("user", "Next action?"))


def test_is_a_backend_and_replays_in_order():
    b = ScriptedBackend([["(move robot hall)", "(scan robot)"], "(stop robot)"])
    assert isinstance(b, Backend)
    first = b.generate(CHAT, n=2)
    assert [c.text for c in first] == ["(move robot hall)", "(scan robot)"]
    assert [c.text for c in b.generate(CHAT, n=3)] == ["(stop robot)"] * 3
    with pytest.raises(BackendError, match="no reply left"):
        b.generate(CHAT)
    assert [c.method for c in b.calls] == ["generate"] * 3
    assert b.calls[0].kwargs["n"] == 2 and b.calls[0].prompt == CHAT


def test_logprobs_sum_and_match_score():
    b = ScriptedBackend(["(grasp robot cup table)"])
    (c,) = b.generate(CHAT)
    assert c.logprob == pytest.approx(sum(t.logprob for t in c.tokens))
    assert "".join(t.token for t in c.tokens) == c.text
    (s,) = b.score(CHAT, [c.text])
    assert s.logprob == pytest.approx(c.logprob)
    assert all(-2.5 <= t.logprob <= -0.05 for t in c.tokens)
    (e,) = b.score(CHAT, [c.text], include_end=True)
    assert e.n_tokens == s.n_tokens + 1


def test_given_logprobs_and_choices_ranking():
    b = ScriptedBackend(
        logprobs={"(scan robot)": -0.5, "(stop robot)": -4.0, "(alert robot)": -2.0}
    )
    ranked = b.generate("prompt", choices=["(stop robot)", "(scan robot)", "(alert robot)"], n=2)
    assert [c.text for c in ranked] == ["(scan robot)", "(alert robot)"]
    assert [c.finish_reason for c in ranked] == ["choice", "choice"]
    assert ranked[0].logprob == pytest.approx(-0.5)


def test_max_tokens_and_stop():
    b = ScriptedBackend(["(place robot cup shelf)\nmore", "(place robot cup shelf)"])
    (stopped,) = b.generate("p", stop=["\n"])
    assert stopped.text == "(place robot cup shelf)" and stopped.complete
    (cut,) = b.generate("p", max_tokens=3)
    assert cut.finish_reason == "length" and not cut.complete
    assert cut.text == "(place robot" and cut.completion_tokens == 3


def test_rule_replies_and_argument_checks():
    b = ScriptedBackend(lambda prompt, n: [f"(scan robot) #{i}" for i in range(n)])
    assert [c.text for c in b.generate("p", n=2)] == ["(scan robot) #0", "(scan robot) #1"]
    with pytest.raises(ConfigError, match="n must be an integer >= 1"):
        b.generate("p", n=0)
    with pytest.raises(ConfigError, match="either grammar= or choices="):
        b.generate("p", grammar='root ::= "a"', choices=["a"])
    with pytest.raises(ConfigError, match="top_p must be a number in"):
        b.generate("p", top_p=0)
    with pytest.raises(ConfigError, match="not one string"):
        b.score("p", "abc")
    with pytest.raises(ConfigError, match="replies must be a list"):
        ScriptedBackend("abc")  # type: ignore[arg-type]


def test_stats_and_close():
    b = ScriptedBackend(["(a b)"])
    b.generate("one two three")
    b.score("one two", ["(a)", "(b c)"])
    st = b.stats()
    assert st.calls == 2 and st.prompt_tokens == 5
    assert st.generated_tokens == 4 and st.scored_tokens == 7
    b.close()
    with pytest.raises(BackendError, match="closed"):
        b.generate("x")


def test_tokens_rejoin_to_text():
    for text in ["(move robot hall)", "  a,b  ", "x\n\n", ""]:
        assert "".join(scripted_tokens(text)) == text
