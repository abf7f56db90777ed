"""Token choice: temperature, top-p, constraints (pure numpy)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ialp.errors import BackendError
from ialp.llm.sampling import choose_token, logsumexp, nucleus_weights, token_logprob

LOGITS = np.array([2.0, 1.0, 0.5, -1.0, -3.0], dtype=np.float32)


class Allowed:
    """A constraint that accepts a fixed set of tokens and counts how it is asked."""

    def __init__(self, mask):
        self.mask = np.asarray(mask, dtype=bool)
        self.single = 0
        self.checked = 0

    def accepts(self, token):
        self.single += 1
        return bool(self.mask[token])

    def allowed(self):
        self.checked += 1
        return np.flatnonzero(self.mask)


def test_logprob_is_log_softmax():
    lp = [token_logprob(LOGITS, t) for t in range(len(LOGITS))]
    assert np.exp(lp).sum() == pytest.approx(1.0, abs=1e-6)
    ref = LOGITS.astype(np.float64) - np.log(np.exp(LOGITS.astype(np.float64)).sum())
    assert lp == pytest.approx(list(ref), abs=1e-6)
    assert logsumexp(np.array([1000.0, 1000.0])) == pytest.approx(1000.0 + np.log(2))


def test_nucleus_keeps_smallest_set_reaching_p():
    p = np.exp(LOGITS - logsumexp(LOGITS))
    w = nucleus_weights(LOGITS, 1.0, 0.8)
    kept = np.flatnonzero(w)
    assert list(kept) == [0, 1]  # p[0] ~ 0.61 < 0.8 <= p[0] + p[1]
    assert p[0] < 0.8 <= p[0] + p[1]
    assert np.count_nonzero(nucleus_weights(LOGITS, 1.0, 1.0)) == len(LOGITS)


def test_greedy_and_constrained_greedy():
    rng = np.random.default_rng(0)
    assert choose_token(LOGITS, temperature=0.0, top_p=1.0, rng=rng) == 0
    allowed = Allowed([False, False, True, True, False])
    assert choose_token(LOGITS, temperature=0.0, top_p=1.0, rng=rng, constraint=allowed) == 2


def test_seeded_sampling_is_reproducible():
    a = [
        choose_token(LOGITS, temperature=1.0, top_p=1.0, rng=np.random.default_rng(7))
        for _ in range(5)
    ]
    b = [
        choose_token(LOGITS, temperature=1.0, top_p=1.0, rng=np.random.default_rng(7))
        for _ in range(5)
    ]
    assert a == b


def test_sampling_follows_the_distribution():
    rng = np.random.default_rng(1)
    draws = [choose_token(LOGITS, temperature=1.0, top_p=1.0, rng=rng) for _ in range(4000)]
    freq = np.bincount(draws, minlength=len(LOGITS)) / len(draws)
    p = np.exp(LOGITS - logsumexp(LOGITS))
    assert freq == pytest.approx(p, abs=0.03)


def test_constrained_sampling_is_the_conditional_distribution():
    """Fast path (first draw accepted) plus fallback equals p restricted to the accepted set."""
    allowed = Allowed([True, False, True, True, False])
    rng = np.random.default_rng(2)
    draws = [
        choose_token(LOGITS, temperature=1.0, top_p=1.0, rng=rng, constraint=allowed)
        for _ in range(4000)
    ]
    assert all(allowed.mask[d] for d in draws)
    p = np.exp(LOGITS - logsumexp(LOGITS)) * allowed.mask
    p /= p.sum()
    freq = np.bincount(draws, minlength=len(LOGITS)) / len(draws)
    assert freq == pytest.approx(p, abs=0.03)


def test_constraint_outside_the_nucleus_falls_back_to_full_vocabulary():
    allowed = Allowed([False, False, False, True, False])
    t = choose_token(
        LOGITS, temperature=1.0, top_p=0.5, rng=np.random.default_rng(0), constraint=allowed
    )
    assert t == 3


def test_constraint_that_accepts_nothing_raises():
    none = Allowed(np.zeros(len(LOGITS), dtype=bool))
    for temperature in (0.0, 1.0):
        with pytest.raises(BackendError, match="accepts no token"):
            choose_token(
                LOGITS,
                temperature=temperature,
                top_p=1.0,
                rng=np.random.default_rng(0),
                constraint=none,
            )


def test_accepted_set_is_only_asked_for_after_a_rejection():
    allowed = Allowed([True, True, True, True, True])
    rng = np.random.default_rng(4)
    for _ in range(20):
        choose_token(LOGITS, temperature=1.0, top_p=1.0, rng=rng, constraint=allowed)
    assert allowed.single == 20 and allowed.checked == 0


@settings(max_examples=60, deadline=None, derandomize=True)
@given(
    st.lists(st.floats(-20, 20), min_size=2, max_size=40),
    st.floats(0.05, 3.0),
    st.floats(0.05, 1.0),
    st.integers(0, 2**32),
)
def test_sampled_token_is_inside_the_nucleus(values, temperature, top_p, seed):
    logits = np.array(values, dtype=np.float32)
    t = choose_token(logits, temperature=temperature, top_p=top_p, rng=np.random.default_rng(seed))
    assert nucleus_weights(logits, temperature, top_p)[t] > 0
