"""Recognition behind one interface: masks with a description, a score and a feature vector.

A :class:`Recognizer` turns a camera frame into :class:`Detection` values. No image–text model
ships in a package here, so the offline default, :class:`SimLabelRecognizer`, takes a
simulator's instance segmentation as a class-agnostic mask source and the simulator's name of
each mask as its description — a stand-in for an open-vocabulary detector (OWL-ViT, LangSAM)
that every fact built on it labels ``sim-labels``. Its ``miss_rate`` drops masks and its
``confusion_rate`` swaps a mask's description for another object's, seeded, so the robustness
of what is built on top can be measured.

A real robot implements the same protocol with its own models, e.g.::

    class OwlVitSam:
        source = "owl-vit+sam"
        def detect(self, frame):
            boxes = owl(frame.rgb, queries)               # text-conditioned boxes
            masks = sam(frame.rgb, boxes)                 # one mask per box
            return [Detection(key=track(m), description=q, mask=m, score=s,
                              feature=clip_image(frame.rgb, m), source=self.source)
                    for m, q, s in zip(masks, labels, scores)]
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from ialp.errors import ConfigError
from ialp.observation import CameraFrame

__all__ = ["Detection", "Recognizer", "SimLabelRecognizer"]


@dataclass(frozen=True, eq=False)
class Detection:
    """One recognised mask: ``key`` identifies the instance across frames (a tracker's id; for
    sim-labels the description), ``mask`` is H×W bool."""

    key: str
    description: str
    mask: np.ndarray
    score: float = 1.0
    feature: np.ndarray | None = None
    source: str = ""

    @property
    def pixels(self) -> int:
        return int(np.count_nonzero(self.mask))


@runtime_checkable
class Recognizer(Protocol):
    source: str

    def detect(self, frame: CameraFrame) -> list[Detection]: ...


class SimLabelRecognizer:
    """The simulator's instance masks and names, with seeded misses and confusions (see the
    module docstring). ``embed`` maps descriptions to feature vectors (text embeddings, so a
    description query can be matched to a mask by similarity); ``min_pixels`` drops specks."""

    source = "sim-labels"

    def __init__(
        self,
        miss_rate: float = 0.0,
        confusion_rate: float = 0.0,
        *,
        seed: int = 0,
        min_pixels: int = 12,
        embed: Callable[[Sequence[str]], np.ndarray] | None = None,
    ) -> None:
        for name, v in (("miss_rate", miss_rate), ("confusion_rate", confusion_rate)):
            if not 0.0 <= v <= 1.0:
                raise ConfigError(f"{name} must be a probability in [0, 1], got {v}")
        self.miss_rate = miss_rate
        self.confusion_rate = confusion_rate
        self.min_pixels = min_pixels
        self.embed = embed
        self._rng = np.random.default_rng(seed)
        self._features: dict[str, np.ndarray] = {}

    def reseed(self, seed: int) -> None:
        self._rng = np.random.default_rng(seed)

    def _feature(self, text: str) -> np.ndarray | None:
        if self.embed is None:
            return None
        if text not in self._features:
            self._features[text] = np.asarray(self.embed([text])[0], float)
        return self._features[text]

    def detect(self, frame: CameraFrame) -> list[Detection]:
        if frame.segmentation is None:
            return []
        seg = frame.segmentation
        names = dict(frame.labels)
        out = []
        for sid, name in sorted(names.items()):
            mask = seg == sid
            n = int(mask.sum())
            if n < self.min_pixels:
                continue
            if self.miss_rate and self._rng.random() < self.miss_rate:
                continue
            described = name
            score = 1.0
            if self.confusion_rate and len(names) > 1 and self._rng.random() < self.confusion_rate:
                others = sorted(v for v in names.values() if v != name)
                described = others[int(self._rng.integers(len(others)))]
                score = 0.5
            text = described.replace("_", " ")
            out.append(
                Detection(
                    key=described,
                    description=text,
                    mask=mask,
                    score=score,
                    feature=self._feature(text),
                    source=self.source,
                )
            )
        return out
