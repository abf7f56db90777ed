"""A fine point cloud of everything the robot has seen, labelled by recognised instance.

The voxel map (5 cm) is for navigation and lookup; grasps and free surfaces need centimetres.
:class:`CloudStore` keeps every frame's back-projected points voxel-downsampled at ``size``
(1 cm by default) inside a height band, each point labelled with the instance whose mask it
fell in (the recogniser's key; unlabelled scenery keeps ``""``). A newer frame relabels the
points it sees again, and points that a frame should have seen in front of what it did see
are carved away (the object that was there has moved). Memory is bounded by ``max_points``
(points farthest from the latest camera are dropped first).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ialp.errors import ConfigError
from ialp.grounding.voxels import _pack, _unpack

if TYPE_CHECKING:
    from ialp.grounding.recognition import Detection
    from ialp.observation import CameraFrame

__all__ = ["CloudStore"]


class CloudStore:
    """See the module docstring."""

    def __init__(
        self,
        size: float = 0.01,
        depth_range: tuple[float, float] = (0.1, 3.5),
        band: tuple[float, float] = (0.01, 2.0),
        max_points: int = 1_500_000,
        carve_margin: float = 0.04,
    ) -> None:
        if not 0.002 <= size <= 0.1:
            raise ConfigError(f"cloud voxel size must be 0.002..0.1 m, got {size}")
        if max_points < 1000:
            raise ConfigError(f"max_points must be >= 1000, got {max_points}")
        self.size = size
        self.depth_range = depth_range
        self.band = band
        self.max_points = max_points
        self.carve_margin = carve_margin
        self.keys = np.zeros(0, np.int64)  # sorted
        self.points = np.zeros((0, 3), np.float32)
        self.owner = np.zeros(0, np.int32)  # index into self.names; 0 = unlabelled
        self.names: list[str] = [""]
        self._index: dict[str, int] = {"": 0}
        self.version = 0  # bumped by every change
        self.touched: dict[str, int] = {}  # instance -> version of its last change
        self._cache: dict[str, tuple[int, np.ndarray]] = {}

    def __len__(self) -> int:
        return len(self.keys)

    def integrate(
        self,
        frame: CameraFrame,
        detections: Sequence[Detection] = (),
        *,
        body: tuple[float, float, float] | None = None,
        skip: Sequence[str] = (),
    ) -> int:
        """Add one frame; ``body`` (x, y, radius) filters the robot's own points out, ``skip``
        names instances not to store (what the hand holds moves with it). Returns the number
        of points kept; a frame without depth or with a bad pose adds nothing."""
        if frame.depth is None or frame.intrinsics is None or frame.pose is None:
            return 0
        if not np.all(np.isfinite(np.asarray(frame.pose, float))):
            return 0
        depth = np.asarray(frame.depth, float)
        near, far = self.depth_range
        valid = depth > 0
        ok = valid & np.isfinite(depth) & (depth > near) & (depth < far)
        if not ok.any():
            return 0
        label = np.zeros(depth.shape, np.int32)
        skipped = np.zeros(depth.shape, bool)
        for det in detections:
            m = np.asarray(det.mask, bool)
            if det.key in skip:
                skipped |= m
                continue
            label[m] = self._id(det.key)
        pts = frame.point_cloud()
        sel = (ok & ~skipped)[valid]
        lab = label[valid][sel]
        pts = pts[sel]
        keep = (pts[:, 2] >= self.band[0]) & (pts[:, 2] <= self.band[1])
        if body is not None:
            bx, by, br = body
            keep &= np.hypot(pts[:, 0] - bx, pts[:, 1] - by) > br
        pts, lab = pts[keep], lab[keep]
        self._carve(frame, depth)
        keys = _pack(pts, self.size)
        # the newest label wins: new points first, then np.unique keeps the first occurrence
        allk = np.concatenate([keys, self.keys])
        allo = np.concatenate([lab, self.owner])
        uk, first = np.unique(allk, return_index=True)
        self.keys, self.owner = uk, allo[first]
        self.points = _unpack(uk, self.size).astype(np.float32)
        for i in np.unique(lab).tolist():
            self.touched[self.names[i]] = self.version + 1
        self.version += 1
        self._bound(np.asarray(frame.pose[:3], float))
        return len(pts)

    def _id(self, key: str) -> int:
        if key not in self._index:
            self._index[key] = len(self.names)
            self.names.append(key)
        return self._index[key]

    def _carve(self, frame: CameraFrame, depth: np.ndarray) -> None:
        """Drop stored points that this frame sees through: they project inside the image in
        front of (nearer than) the depth measured there by more than ``carve_margin``."""
        if not len(self.points):
            return
        fx, fy, cx, cy = frame.intrinsics  # type: ignore[misc]
        w, x, y, z = frame.pose[3:7]  # type: ignore[index]
        rot = np.array(
            [
                [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
            ]
        )
        cam = (self.points - np.asarray(frame.pose[:3], float)) @ rot  # world -> optical
        zc = cam[:, 2]
        front = zc > self.depth_range[0]
        u = np.full(len(zc), -1, np.int64)
        v = np.full(len(zc), -1, np.int64)
        u[front] = np.floor(cam[front, 0] / zc[front] * fx + cx).astype(np.int64)
        v[front] = np.floor(cam[front, 1] / zc[front] * fy + cy).astype(np.int64)
        h, wd = depth.shape
        inside = front & (u >= 0) & (u < wd) & (v >= 0) & (v < h)
        idx = np.flatnonzero(inside)
        d = depth[v[idx], u[idx]]
        seen_through = (d > 0) & (zc[idx] < d - self.carve_margin)
        gone = idx[seen_through]
        if len(gone):
            for i in np.unique(self.owner[gone]).tolist():
                self.touched[self.names[i]] = self.version + 1
            keep = np.ones(len(self.keys), bool)
            keep[gone] = False
            self.keys, self.owner, self.points = (
                self.keys[keep],
                self.owner[keep],
                self.points[keep],
            )

    def _bound(self, camera: np.ndarray) -> None:
        if len(self.keys) <= self.max_points:
            return
        d = np.linalg.norm(self.points - camera, axis=1)
        keep = np.sort(np.argsort(d, kind="stable")[: self.max_points])
        self.keys, self.owner, self.points = self.keys[keep], self.owner[keep], self.points[keep]

    def forget(self, key: str) -> None:
        """Drop an instance's points (the robot picked it up: it is no longer there)."""
        i = self._index.get(key)
        if i is None:
            return
        keep = self.owner != i
        self.keys, self.owner, self.points = self.keys[keep], self.owner[keep], self.points[keep]
        self.version += 1
        self.touched[key] = self.version

    def instance(self, key: str) -> np.ndarray:
        """The points labelled ``key`` (N x 3)."""
        i = self._index.get(key)
        if i is None:
            return np.zeros((0, 3))
        if self._cache.get(key, (None,))[0] != self.version:
            self._cache[key] = (self.version, self.points[self.owner == i].astype(float))
        return self._cache[key][1]

    def around(self, lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Points inside the box ``lo``..``hi`` and their labels (instance keys' indices)."""
        from ialp.grounding.voxels import _OFFSET

        # the keys sort by x cell first: slice that range, then filter it
        ix = np.floor(np.array([lo[0], hi[0]]) / self.size).astype(np.int64) + _OFFSET
        a, b = np.searchsorted(self.keys, [ix[0] << 42, (ix[1] + 1) << 42])
        pts, own = self.points[a:b], self.owner[a:b]
        m = np.all((pts >= lo) & (pts <= hi), axis=1)
        return pts[m].astype(float), own[m]
