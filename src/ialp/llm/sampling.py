"""Token choice from logits: temperature, nucleus (top-p), an optional constraint.

Pure numpy, so it is tested without a model. The log-probability a backend reports for a
token is always :func:`token_logprob` of the raw logits: the model's own distribution at
temperature 1, before top-p or any constraint.

Constraint handling (grammar): a token is first drawn from the temperature/top-p
distribution ``p``; if the constraint accepts it, it is kept, otherwise a token is drawn from
``p`` restricted to the accepted set. Both paths together give exactly ``p`` conditioned on
the accepted set, while the full-vocabulary check is only paid for when the first draw is
rejected. When the nucleus holds no accepted token, the whole vocabulary (at the same
temperature) is used instead.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
import numpy.typing as npt

from ialp.errors import BackendError

__all__ = [
    "Constraint",
    "choose_token",
    "logsumexp",
    "nucleus_weights",
    "token_logprob",
]

FloatArray = npt.NDArray[np.floating]


def logsumexp(logits: FloatArray) -> float:
    """``log(sum(exp(logits)))`` computed stably in float64."""
    m = float(np.max(logits))
    if not np.isfinite(m):
        raise BackendError("the model returned no finite logit")
    return m + float(np.log(np.sum(np.exp(logits.astype(np.float64) - m))))


def token_logprob(logits: FloatArray, token: int, lse: float | None = None) -> float:
    """The model's log-probability of ``token``: ``logits[token] - logsumexp(logits)``."""
    if lse is None:
        lse = logsumexp(logits)
    return float(logits[token]) - lse


def nucleus_weights(
    logits: FloatArray, temperature: float, top_p: float
) -> npt.NDArray[np.float64]:
    """Unnormalised sampling weights at ``temperature`` restricted to the top-``p`` nucleus.

    The nucleus is the smallest set of most probable tokens whose probability reaches
    ``top_p`` (ties at the boundary broken by token id). ``temperature`` must be > 0.
    """
    z = logits.astype(np.float64) / temperature
    w = np.exp(z - np.max(z))
    if top_p >= 1.0:
        return w
    total = w.sum()
    order = np.argsort(-w, kind="stable")
    cum = np.cumsum(w[order])
    keep = int(np.searchsorted(cum, top_p * total, side="left")) + 1
    out = np.zeros_like(w)
    idx = order[:keep]
    out[idx] = w[idx]
    return out


def _draw(weights: npt.NDArray[np.float64], rng: np.random.Generator) -> int:
    cum = np.cumsum(weights)
    total = cum[-1]
    if not total > 0:
        raise BackendError("no token has a positive probability")
    u = rng.random() * total
    return int(min(np.searchsorted(cum, u, side="right"), len(cum) - 1))


class Constraint(Protocol):
    """What token choice needs from a constraint (a grammar state)."""

    def accepts(self, token: int) -> bool:
        """Whether ``token`` may come next."""
        ...

    def allowed(self) -> npt.NDArray[np.intp]:
        """Every token that may come next (ids, any order)."""
        ...


def choose_token(
    logits: FloatArray,
    *,
    temperature: float,
    top_p: float,
    rng: np.random.Generator,
    constraint: Constraint | None = None,
) -> int:
    """Pick the next token (see the module documentation for the constraint rule).

    ``temperature == 0`` is greedy: the most probable accepted token.
    """
    if temperature == 0.0:
        best = int(np.argmax(logits))
        if constraint is None or constraint.accepts(best):
            return best
        ids = constraint.allowed()
        if not len(ids):
            raise BackendError("the grammar accepts no token here")
        return int(ids[int(np.argmax(logits[ids]))])
    weights = nucleus_weights(logits, temperature, top_p)
    token = _draw(weights, rng)
    if constraint is None or constraint.accepts(token):
        return token
    ids = constraint.allowed()
    if not len(ids):
        raise BackendError("the grammar accepts no token here")
    w = weights[ids]
    if not w.sum() > 0:  # the nucleus holds no accepted token: use the whole distribution
        w = nucleus_weights(logits, temperature, 1.0)[ids]
        if not w.sum() > 0:  # every accepted token underflowed: take the best
            return int(ids[int(np.argmax(logits[ids]))])
    return int(ids[_draw(w, rng)])
