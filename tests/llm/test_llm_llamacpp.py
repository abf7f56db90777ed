"""The embedded llama.cpp backend with the real SmolLM2 and Gemma 3 models."""

from __future__ import annotations

import re

import pytest

from conftest import needs_llama
from ialp.errors import BackendError, BackendUnavailable, ConfigError
from ialp.llm import MODELS, Message, ModelSource, make_backend
from ialp.llm.chat import JinjaChatTemplate, PlainChatTemplate

pytestmark = [pytest.mark.integration, needs_llama]

SYSTEM = (
    "You control a home robot. Answer with one PDDL action such as (move robot kitchen) "
    "and nothing else. Actions: (move robot ROOM), (scan robot ROOM), (grasp robot ITEM), "
    "(place robot ITEM PLACE). Rooms: kitchen, hallway, bedroom. Items: cup, book."
)
CHAT = (Message("system", SYSTEM), Message("user", "The cup is in the kitchen. Next action?"))
CHAT2 = (Message("system", SYSTEM), Message("user", "The book is in the bedroom. Next action?"))

GRAMMAR = r"""
root ::= "(" act ")"
act ::= ("move robot " room | "scan robot " room | "grasp robot " item
  | "place robot " item " " place)
room ::= "kitchen" | "hallway" | "bedroom"
item ::= "cup" | "book"
place ::= "table" | "shelf"
"""
GRAMMAR_RE = re.compile(
    r"\((move robot (kitchen|hallway|bedroom)|scan robot (kitchen|hallway|bedroom)"
    r"|grasp robot (cup|book)|place robot (cup|book) (table|shelf))\)"
)
ACTIONS = [
    "(move robot kitchen)",
    "(move robot bedroom)",
    "(scan robot kitchen)",
    "(grasp robot cup)",
    "(grasp robot book)",
    "(place robot cup table)",
]


#: In the default (parallel) mode sampled and scored values of the same text differ by the
#: order of float sums over interleaved cache cells (see ialp.llm.llamacpp); measured up to
#: ~0.2 nat for a ten-token action with Gemma. exact=True makes them identical.
PARALLEL_TOL = 0.3


def _consistent(backend, prompt, completions, tol):
    """Summed logprobs equal the tokens' and match score() of the same text."""
    compared = 0
    for c in completions:
        assert c.logprob == pytest.approx(sum(t.logprob for t in c.tokens), abs=1e-9)
        assert all(t.logprob <= 0 for t in c.tokens)
        if "".join(t.token for t in c.tokens) != c.text:
            continue  # cut by a stop string inside a token
        (s,) = backend.score(prompt, [c.text])
        if [t.token for t in s.tokens] != [t.token for t in c.tokens]:
            continue  # the sampled tokens are not the text's canonical tokenisation
        assert s.logprob == pytest.approx(c.logprob, abs=tol), c.text
        for a, b in zip(s.tokens, c.tokens, strict=True):
            assert a.logprob == pytest.approx(b.logprob, abs=tol)
        compared += 1
    return compared


def test_smollm2_uses_its_chat_template(smollm2):
    assert isinstance(smollm2.chat_template, JinjaChatTemplate)
    text = smollm2.render(CHAT)
    assert text.endswith("<|im_start|>assistant\n")
    assert smollm2.chat_template.end_text == "<|im_end|>"


def test_generate_n4_logprobs_match_score(smollm2_exact):
    b = smollm2_exact
    out = b.generate(CHAT, n=4, max_tokens=16, temperature=1.0, stop=["\n"], seed=11)
    assert len(out) == 4
    for c in out:
        assert c.prompt_tokens > 50 and c.completion_tokens >= len(c.tokens)
        assert c.backend == "llama-cpp" and c.model == "smollm2-135m"
    assert _consistent(b, CHAT, out, tol=1e-9) >= 3  # exact mode: identical values


def test_parallel_samples_agree_with_score(smollm2):
    out = smollm2.generate(CHAT, n=6, max_tokens=24, temperature=1.2, grammar=GRAMMAR, seed=4)
    assert _consistent(smollm2, CHAT, out, tol=PARALLEL_TOL) >= 4


def test_grammar_output_matches_and_logprobs_are_the_models_own(smollm2):
    out = smollm2.generate(CHAT, n=6, max_tokens=24, temperature=1.5, grammar=GRAMMAR, seed=5)
    assert len(out) == 6
    for c in out:
        assert GRAMMAR_RE.fullmatch(c.text), c.text
        assert c.finish_reason == "stop" and c.complete
        assert c.end_logprob is not None and c.end_logprob <= 0
    # the reported values are the unconstrained log-softmax: score() (no grammar) agrees
    assert _consistent(smollm2, CHAT, out, tol=PARALLEL_TOL) >= 4
    assert len({c.text for c in out}) >= 2  # temperature 1.5 samples differ


def test_grammar_that_does_not_parse(smollm2):
    with pytest.raises(ConfigError, match="does not parse"):
        smollm2.generate(CHAT, grammar="root ::= (")


def test_seeded_sampling_is_reproducible(smollm2):
    kw = dict(n=4, max_tokens=12, temperature=1.0, stop=["\n"])
    smollm2.clear_cache()
    a = smollm2.generate(CHAT, seed=42, **kw)  # cold
    smollm2.generate(CHAT2, seed=1, **kw)  # something else in between
    b = smollm2.generate(CHAT, seed=42, **kw)  # on top of the shared system turn
    assert b[0].cached_tokens > 0
    assert [(c.text, c.logprob) for c in a] == [(c.text, c.logprob) for c in b]
    other = smollm2.generate(CHAT, seed=43, **kw)
    assert [c.text for c in other] != [c.text for c in a]


def test_exact_mode_samples_do_not_depend_on_n(smollm2_exact):
    kw = dict(max_tokens=12, temperature=1.0, stop=["\n"], seed=42)
    four = smollm2_exact.generate(CHAT, n=4, **kw)
    two = smollm2_exact.generate(CHAT, n=2, **kw)
    assert [(c.text, c.logprob) for c in two] == [(c.text, c.logprob) for c in four[:2]]


def test_cached_prefix_scoring_equals_cold(smollm2):
    smollm2.clear_cache()
    cold = smollm2.score(CHAT2, ACTIONS)
    assert all(s.cached_tokens == 0 for s in cold)
    smollm2.score(CHAT, ACTIONS[:1])  # the cache now holds CHAT; CHAT2 shares its system turn
    warm = smollm2.score(CHAT2, ACTIONS)
    assert warm[0].cached_tokens >= 60 and warm[0].cached_tokens < warm[0].prefix_tokens
    for a, b in zip(cold, warm, strict=True):
        assert a.text == b.text and a.n_tokens == b.n_tokens
        assert b.logprob == pytest.approx(a.logprob, abs=1e-9)
    # one at a time (a single-branch tree) gives nearly the same as the whole tree
    for a in cold[:3]:
        (single,) = smollm2.score(CHAT2, [a.text])
        assert single.logprob == pytest.approx(a.logprob, abs=PARALLEL_TOL)


def test_generation_reports_cache_reuse(smollm2):
    smollm2.clear_cache()
    before = smollm2.stats()
    (first,) = smollm2.generate(CHAT, max_tokens=4, seed=0)
    (second,) = smollm2.generate(CHAT2, max_tokens=4, seed=0)
    assert first.cached_tokens == 0
    assert 60 <= second.cached_tokens < second.prompt_tokens
    several = smollm2.generate(CHAT2, n=3, max_tokens=4, seed=0)
    assert [c.cached_tokens for c in several] == [several[0].prompt_tokens] * 3
    after = smollm2.stats()
    assert after.calls - before.calls == 3
    assert (
        after.cached_tokens - before.cached_tokens
        == second.cached_tokens + several[0].prompt_tokens
    )
    assert after.evaluated_tokens - before.evaluated_tokens == (
        first.prompt_tokens + second.prompt_tokens - second.cached_tokens
    )


def test_choices_are_scored_and_ranked(smollm2):
    ranked = smollm2.generate(CHAT, choices=ACTIONS, n=3)
    scores = {s.text: s.logprob for s in smollm2.score(CHAT, ACTIONS)}
    best = sorted(ACTIONS, key=lambda a: -scores[a])[:3]
    assert [c.text for c in ranked] == best
    assert all(c.finish_reason == "choice" for c in ranked)
    assert [c.logprob for c in ranked] == pytest.approx([scores[a] for a in best], abs=1e-6)


def test_include_end_scores_the_end_of_turn(smollm2):
    (c,) = smollm2.generate(CHAT, max_tokens=24, temperature=0.0, grammar=GRAMMAR)
    assert c.finish_reason == "stop" and c.end_logprob is not None
    (plain,) = smollm2.score(CHAT, [c.text])
    (ended,) = smollm2.score(CHAT, [c.text], include_end=True)
    assert ended.n_tokens == plain.n_tokens + 1
    assert ended.tokens[-1].token == ""  # <|im_end|> is a control token without text
    assert ended.logprob == pytest.approx(c.logprob + c.end_logprob, abs=0.05)


def test_cut_off_and_raw_prompts(smollm2):
    (cut,) = smollm2.generate(CHAT, max_tokens=2, temperature=0.0)
    assert cut.finish_reason == "length" and not cut.complete and cut.completion_tokens == 2
    raw = "Robot plan for fetching a cup:\n1. (move robot kitchen)\n2."
    out = smollm2.generate(raw, n=2, max_tokens=12, stop=["\n"], seed=1)
    assert len(out) == 2 and all("\n" not in c.text for c in out)
    (s,) = smollm2.score(raw, [" (scan robot kitchen)"], include_end=True)
    assert s.n_tokens >= 2


def test_limits_and_refusals(smollm2):
    with pytest.raises(BackendError, match="cannot read images"):
        smollm2.generate((Message("user", "what is this?", image=b"\x89PNG"),))
    with pytest.raises(ConfigError, match="exceed the context"):
        smollm2.generate("word " * 5000)
    with pytest.raises(ConfigError, match="exceed the context"):
        smollm2.generate(CHAT, max_tokens=5000)


def test_missing_model_package_names_the_pip_command():
    from ialp.llm.models import _package_dir

    MODELS.register(
        "ghost-1m",
        lambda: ModelSource(
            "ghost-1m",
            "ialp-ghost-weights",
            "pip install ialp-ghost-weights",
            "plain",
            lambda cache: _package_dir("ialp_ghost_weights", "pip install ialp-ghost-weights"),
        ),
    )
    try:
        with pytest.raises(BackendUnavailable, match="pip install ialp-ghost-weights"):
            make_backend("llama-cpp", environ={}, model="ghost-1m")
    finally:
        MODELS.unregister("ghost-1m")


# -- Gemma 3 270M: a base model, chats rendered as a plain transcript ----------------------


def test_gemma_renders_chats_as_plain_text(gemma3):
    assert isinstance(gemma3.chat_template, PlainChatTemplate)
    text = gemma3.render(CHAT)
    assert text.startswith("System:\n") and text.endswith(
        "User:\n" + CHAT[1].content + "\n\nAssistant:\n"
    )


def test_gemma_generate_n4_matches_score(gemma3_exact):
    out = gemma3_exact.generate(CHAT, n=4, max_tokens=16, temperature=1.0, stop=["\n"], seed=2)
    assert len(out) == 4
    assert _consistent(gemma3_exact, CHAT, out, tol=1e-9) >= 3


def test_gemma_grammar(gemma3):
    constrained = gemma3.generate(CHAT, n=4, max_tokens=24, grammar=GRAMMAR, seed=3)
    assert all(GRAMMAR_RE.fullmatch(c.text) for c in constrained), [c.text for c in constrained]
    assert _consistent(gemma3, CHAT, constrained, tol=PARALLEL_TOL) >= 3


def test_gemma_cached_prefix_scoring_equals_cold(gemma3):
    gemma3.clear_cache()
    cold = gemma3.score(CHAT2, ACTIONS[:4])
    gemma3.score(CHAT, ACTIONS[:1])
    warm = gemma3.score(CHAT2, ACTIONS[:4])
    assert warm[0].cached_tokens > 0
    # the prefix's logits are bit-identical cold and cached, so the tree gives the same values
    assert [s.logprob for s in warm] == pytest.approx([s.logprob for s in cold], abs=1e-9)


def test_default_backend_is_the_embedded_smollm2():
    from ialp.llm.llamacpp import LlamaCppBackend

    b = make_backend(environ={})
    try:
        assert isinstance(b, LlamaCppBackend) and b.model == "smollm2-135m"
        assert b.stats().calls == 0 and "smollm2" in repr(b)
    finally:
        b.close()
    with pytest.raises(BackendError, match="closed"):
        b.generate(CHAT)


def test_passive_openmp_wait_unless_set():
    import os
    import subprocess
    import sys

    code = (
        "import os; from ialp.llm.llamacpp import LlamaCppBackend; "
        "b = LlamaCppBackend(); print(os.environ.get('OMP_WAIT_POLICY')); b.close()"
    )
    env = {k: v for k, v in os.environ.items() if k != "OMP_WAIT_POLICY"}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert out.stdout.split()[-1] == "PASSIVE", out.stderr[-500:]
    env["OMP_WAIT_POLICY"] = "active"
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert out.stdout.split()[-1] == "active", out.stderr[-500:]
