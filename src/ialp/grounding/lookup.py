"""Open-vocabulary lookup: a description matched against the map's instances.

A query ("the pill box") is compared with each instance's description by the cosine of their
text embeddings when the instances carry features (the offline MiniLM model), else by word
overlap. "A near B", "A on B" and "A in B" are resolved as OK-Robot does: among the instances
matching A, the one whose points come closest to the best instance of B.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ialp.grounding.voxels import Instance, VoxelMap

__all__ = ["Lookup", "Match"]

_STOP = {"the", "a", "an", "of", "my", "this", "that"}
_RELATION = re.compile(r"^(?P<a>.+?)\s+(?:near|next to|by|on|in|inside|at)\s+(?P<b>.+)$")


@dataclass(frozen=True)
class Match:
    instance: Instance
    score: float
    via: str = ""  # the related instance, for "A near B"


def _words(text: str) -> set[str]:
    return {w for w in re.findall(r"[a-z0-9]+", text.lower().replace("_", " ")) if w not in _STOP}


class Lookup:
    """``embed`` maps texts to vectors; ``threshold`` is the least score that counts as a
    match (cosine for embeddings, Jaccard for words)."""

    def __init__(
        self,
        vmap: VoxelMap,
        embed: Callable[[Sequence[str]], np.ndarray] | None = None,
        threshold: float = 0.6,
        vocabulary: Sequence[str] = (),
    ) -> None:
        self.vmap = vmap
        self.embed = embed
        self.threshold = threshold
        self.vocabulary = [v.lower() for v in vocabulary]
        self._cache: dict[str, np.ndarray] = {}
        self._owner: dict[str, str] = {}

    def similarity(self, query: str, description: str, feature: np.ndarray | None = None) -> float:
        """How well ``description`` (with its ``feature``, when it has one) answers
        ``query``. With a ``vocabulary`` (the names the robot looks for), a description only
        answers the vocabulary entry it is most similar to: "pill box" does not answer "paper
        box", however close their embeddings."""
        if self.vocabulary:
            owner = self._owner.get(description)
            if owner is None:
                owner = max(self.vocabulary, key=lambda v: self._raw(v, description, feature))
                self._owner[description] = owner
            if owner != query.lower() and query.lower() in self.vocabulary:
                return 0.0
        return self._raw(query, description, feature)

    def _raw(self, query: str, description: str, feature: np.ndarray | None) -> float:
        q = self._vec(query)
        if q is not None:
            f = feature if feature is not None else self._vec(description)
            if f is not None:
                return float(q @ (f / (np.linalg.norm(f) or 1.0)))
        a, b = _words(query), _words(description)
        return len(a & b) / max(1, len(a | b))

    def _vec(self, text: str) -> np.ndarray | None:
        if self.embed is None:
            return None
        if text not in self._cache:
            v = np.asarray(self.embed([text])[0], float)
            self._cache[text] = v / (np.linalg.norm(v) or 1.0)
        return self._cache[text]

    def scores(self, description: str) -> list[Match]:
        """Every instance with voxels, best first."""
        out = []
        for inst in self.vmap.instances.values():
            if not inst.voxels:
                continue
            out.append(Match(inst, self.similarity(description, inst.description, inst.feature)))
        out.sort(key=lambda m: -m.score)
        return out

    def find(self, description: str) -> Match | None:
        """The instance a description names, or ``None`` when nothing matches well enough."""
        m = _RELATION.match(description.strip().lower())
        direct = [x for x in self.scores(description) if x.score >= self.threshold]
        if direct and (m is None or direct[0].score >= 0.95):
            return direct[0]
        if m is None:
            return None
        anchors = [x for x in self.scores(m.group("b")) if x.score >= self.threshold]
        cands = [x for x in self.scores(m.group("a")) if x.score >= self.threshold]
        if not anchors or not cands:
            return None
        from scipy.spatial import cKDTree

        anchor = anchors[0].instance
        tree = cKDTree(anchor.points(self.vmap.size))
        best = min(
            cands, key=lambda c: float(tree.query(c.instance.points(self.vmap.size))[0].min())
        )
        return Match(best.instance, best.score, via=anchor.key)
