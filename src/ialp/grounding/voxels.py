"""A voxel map built from every RGB-D frame the robot has seen.

Each frame is back-projected with its intrinsics and camera pose (``CameraFrame.point_cloud``),
limited to a depth range, and binned into voxels (5 cm by default, as OK-Robot and HomeRobot).
Every voxel keeps how often it was hit and, per recognised instance, how often a pixel of that
instance fell in it; every instance keeps its description, a feature vector averaged over its
views (weighted by the pixels seen) and its voxels. Memory is bounded: past ``max_voxels`` the
voxels hit least often are dropped.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ialp.errors import ConfigError

if TYPE_CHECKING:
    from ialp.grounding.recognition import Detection
    from ialp.observation import CameraFrame

__all__ = ["Instance", "VoxelMap"]

_OFFSET = 1 << 20  # voxel indices are packed as three 21-bit fields


@dataclass
class Instance:
    """One object instance of the map: what recognition called it and where it was seen."""

    key: str  # the recogniser's instance id (sim-labels: the mask's label)
    description: str
    feature: np.ndarray | None = None
    weight: float = 0.0  # pixels seen, over all views
    views: int = 0
    source: str = ""
    score: float = 0.0  # mean recognition score
    voxels: dict[int, float] = field(default_factory=dict)  # packed voxel -> pixel hits

    def points(self, size: float) -> np.ndarray:
        """Centres of the instance's voxels (N x 3)."""
        if not self.voxels:
            return np.zeros((0, 3))
        return _unpack(np.fromiter(self.voxels, np.int64, len(self.voxels)), size)

    def centroid(self, size: float) -> np.ndarray | None:
        if not self.voxels:
            return None
        keys = np.fromiter(self.voxels, np.int64, len(self.voxels))
        w = np.fromiter(self.voxels.values(), float, len(self.voxels))
        return (_unpack(keys, size) * w[:, None]).sum(0) / w.sum()


class VoxelMap:
    """See the module docstring. ``size`` is the voxel edge (m), ``depth_range`` the usable
    depth (m), ``stride`` the pixel step when back-projecting, ``max_voxels`` the bound."""

    def __init__(
        self,
        size: float = 0.05,
        depth_range: tuple[float, float] = (0.1, 4.0),
        stride: int = 2,
        max_voxels: int = 400_000,
    ) -> None:
        if not 0.005 <= size <= 1.0:
            raise ConfigError(f"voxel size must be 0.005..1 m, got {size}")
        if not 0 <= depth_range[0] < depth_range[1]:
            raise ConfigError(f"depth range must be 0 <= near < far, got {depth_range}")
        if stride < 1 or max_voxels < 100:
            raise ConfigError("stride must be >= 1 and max_voxels >= 100")
        self.size = size
        self.depth_range = depth_range
        self.stride = stride
        self.max_voxels = max_voxels
        self.keys = np.zeros(0, np.int64)  # sorted
        self.hits = np.zeros(0, np.float64)
        self.instances: dict[str, Instance] = {}
        self.frames = 0
        self.rejected: list[str] = []  # why frames were left out

    def __len__(self) -> int:
        return len(self.keys)

    def integrate(
        self,
        frame: CameraFrame,
        detections: Sequence[Detection] = (),
        *,
        body: tuple[float, float, float] | None = None,
    ) -> int:
        """Add one frame and its recognised masks; returns the number of points used. A frame
        without usable depth or with a bad pose is left out (the reason goes to ``rejected``).
        ``body`` = (x, y, radius): points of the robot itself, inside that vertical cylinder,
        are filtered out (a robot's self-filter)."""
        if frame.depth is None or frame.intrinsics is None or frame.pose is None:
            self.rejected.append(f"{frame.name}: no depth, intrinsics or pose")
            return 0
        if not np.all(np.isfinite(np.asarray(frame.pose, float))):
            self.rejected.append(f"{frame.name}: the camera pose is not finite")
            return 0
        s = self.stride
        depth = np.asarray(frame.depth, float)[::s, ::s]
        near, far = self.depth_range
        ok = np.isfinite(depth) & (depth > near) & (depth < far)
        if not ok.any():
            self.rejected.append(f"{frame.name}: no depth within {near}..{far} m")
            return 0
        pts = frame.point_cloud(stride=s)  # the pixels with a return, row-major
        in_range = ok[depth > 0]  # aligned with point_cloud's order
        if body is not None:
            bx, by, br = body
            mine = np.hypot(pts[:, 0] - bx, pts[:, 1] - by) <= br
            in_range &= ~mine
        pts = pts[in_range]
        keys = _pack(pts, self.size)
        self._add(keys, np.ones(len(keys)))
        for det in detections:
            mask = np.asarray(det.mask, bool)[::s, ::s]
            sel = (mask & ok)[depth > 0][in_range]
            if not sel.any():
                continue
            ik, counts = np.unique(keys[sel], return_counts=True)
            inst = self.instances.get(det.key)
            if inst is None:
                inst = self.instances[det.key] = Instance(
                    det.key, det.description, source=det.source
                )
            for k, c in zip(ik.tolist(), counts.tolist(), strict=True):
                inst.voxels[k] = inst.voxels.get(k, 0.0) + c
            n = float(sel.sum())
            if det.feature is not None:
                f = np.asarray(det.feature, float)
                inst.feature = (
                    f
                    if inst.feature is None
                    else (inst.feature * inst.weight + f * n) / (inst.weight + n)
                )
            inst.score = (inst.score * inst.views + det.score) / (inst.views + 1)
            inst.weight += n
            inst.views += 1
        self.frames += 1
        self._bound()
        return len(pts)

    def _add(self, keys: np.ndarray, weights: np.ndarray) -> None:
        allk = np.concatenate([self.keys, keys])
        allw = np.concatenate([self.hits, weights])
        uk, inv = np.unique(allk, return_inverse=True)
        self.keys = uk
        self.hits = np.bincount(inv, weights=allw, minlength=len(uk))

    def _bound(self) -> None:
        if len(self.keys) <= self.max_voxels:
            return
        keep = np.argsort(-self.hits, kind="stable")[: self.max_voxels]
        keep.sort()
        dropped = np.setdiff1d(self.keys, self.keys[keep], assume_unique=True)
        self.keys, self.hits = self.keys[keep], self.hits[keep]
        gone = set(dropped.tolist())
        for inst in self.instances.values():
            for k in gone.intersection(inst.voxels):
                del inst.voxels[k]

    def points(self, min_hits: float = 1.0) -> np.ndarray:
        """Centres of the voxels hit at least ``min_hits`` times (N x 3)."""
        return _unpack(self.keys[self.hits >= min_hits], self.size)

    def instance_of_voxels(self) -> dict[int, str]:
        """Each voxel's dominant instance (for pictures)."""
        best: dict[int, tuple[float, str]] = {}
        for inst in self.instances.values():
            for k, w in inst.voxels.items():
                if k not in best or w > best[k][0]:
                    best[k] = (w, inst.key)
        return {k: v[1] for k, v in best.items()}


def _pack(points: np.ndarray, size: float) -> np.ndarray:
    idx = np.floor(points / size).astype(np.int64) + _OFFSET
    if len(idx) and (idx.min() < 0 or idx.max() >= 2 * _OFFSET):  # pragma: no cover
        raise ConfigError(f"points beyond ±{_OFFSET * size:.0f} m cannot be mapped")
    return (idx[:, 0] << 42) | (idx[:, 1] << 21) | idx[:, 2]


def _unpack(keys: np.ndarray, size: float) -> np.ndarray:
    x = (keys >> 42) & ((1 << 21) - 1)
    y = (keys >> 21) & ((1 << 21) - 1)
    z = keys & ((1 << 21) - 1)
    return (np.stack([x, y, z], axis=1) - _OFFSET + 0.5) * size
