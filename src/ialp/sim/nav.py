"""The base's navigation: a 2D occupancy grid of the room, inflated by the base's radius, and
shortest paths on it (8-connected Dijkstra from the robot's cell, then the path to a goal).

The grid is the robot's prior map of the room, rasterised from the scene's static geometry
(what a lab would build once with SLAM). Loose objects on the floor (the bucket) are obstacles
where they stand when the grid is made; :meth:`NavGrid.refresh` re-rasterises them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["NavGrid", "Path2D"]


@dataclass(frozen=True)
class Path2D:
    points: tuple[tuple[float, float], ...]

    @property
    def length(self) -> float:
        p = np.asarray(self.points)
        return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum()) if len(p) > 1 else 0.0


class NavGrid:
    """Occupancy grid over ``extent`` = (xmin, xmax, ymin, ymax), ``res`` metres per cell."""

    def __init__(self, extent: tuple[float, float, float, float], res: float = 0.05) -> None:
        self.extent = extent
        self.res = res
        self.nx = round((extent[1] - extent[0]) / res)
        self.ny = round((extent[3] - extent[2]) / res)
        self.occupied = np.zeros((self.nx, self.ny), bool)
        self.free = np.ones((self.nx, self.ny), bool)
        self._dist: np.ndarray | None = None
        self._pred: np.ndarray | None = None
        self._source: int | None = None

    def clear(self) -> None:
        self.occupied[:] = False

    def add_box(self, center: np.ndarray, half: np.ndarray, rot: np.ndarray) -> None:
        """Mark the footprint of an oriented box (``rot`` 3x3, world frame)."""
        corners = []
        for sx in (-1, 1):
            for sy in (-1, 1):
                for sz in (-1, 1):
                    corners.append(center + rot @ (half * np.array([sx, sy, sz])))
        c = np.asarray(corners)[:, :2]
        lo = self.cell(c.min(0))
        hi = self.cell(c.max(0))
        # exact test for each cell centre in the bounding rectangle
        xs = np.arange(lo[0], hi[0] + 1)
        ys = np.arange(lo[1], hi[1] + 1)
        if not len(xs) or not len(ys):
            return
        gx, gy = np.meshgrid(xs, ys, indexing="ij")
        px = self.extent[0] + (gx + 0.5) * self.res - center[0]
        py = self.extent[2] + (gy + 0.5) * self.res - center[1]
        # project onto the box's horizontal axes (its footprint is the projection's hull; for
        # yaw-only boxes this is exact)
        ax, ay = rot[:2, 0], rot[:2, 1]
        hx = abs(half[0] * np.linalg.norm(ax)) + abs(half[2] * abs(rot[2, 0]))
        hy = abs(half[1] * np.linalg.norm(ay)) + abs(half[2] * abs(rot[2, 1]))
        nax = ax / (np.linalg.norm(ax) or 1)
        nay = ay / (np.linalg.norm(ay) or 1)
        u = px * nax[0] + py * nax[1]
        v = px * nay[0] + py * nay[1]
        inside = (np.abs(u) <= hx + self.res / 2) & (np.abs(v) <= hy + self.res / 2)
        gx, gy = gx[inside], gy[inside]
        ok = (gx >= 0) & (gx < self.nx) & (gy >= 0) & (gy < self.ny)
        self.occupied[gx[ok], gy[ok]] = True

    def inflate(self, radius: float) -> None:
        from scipy.ndimage import distance_transform_edt

        d = distance_transform_edt(~self.occupied) * self.res
        self.free = d > radius
        self._dist = None

    def cell(self, xy: np.ndarray | tuple[float, float]) -> tuple[int, int]:
        return (
            math.floor((xy[0] - self.extent[0]) / self.res),
            math.floor((xy[1] - self.extent[2]) / self.res),
        )

    def center(self, c: tuple[int, int]) -> tuple[float, float]:
        return (self.extent[0] + (c[0] + 0.5) * self.res, self.extent[2] + (c[1] + 0.5) * self.res)

    def is_free(self, xy: tuple[float, float] | np.ndarray) -> bool:
        i, j = self.cell(xy)
        return 0 <= i < self.nx and 0 <= j < self.ny and bool(self.free[i, j])

    def _solve(self, start: tuple[float, float]) -> None:
        from scipy.sparse import coo_matrix
        from scipy.sparse.csgraph import dijkstra

        s = self.cell(start)
        sid = s[0] * self.ny + s[1]
        if self._source == sid and self._dist is not None:
            return
        free = self.free.copy()
        if 0 <= s[0] < self.nx and 0 <= s[1] < self.ny:
            free[s] = True  # the robot's own cell (after a localisation error) is never a wall
        ii, jj = np.nonzero(free)
        ids = ii * self.ny + jj
        rows, cols, w = [], [], []
        for dx, dy in ((1, 0), (0, 1), (1, 1), (1, -1)):
            i2, j2 = ii + dx, jj + dy
            ok = (i2 >= 0) & (i2 < self.nx) & (j2 >= 0) & (j2 < self.ny)
            ok[ok] &= free[i2[ok], j2[ok]]
            rows.append(ids[ok])
            cols.append(i2[ok] * self.ny + j2[ok])
            w.append(np.full(int(ok.sum()), self.res * math.hypot(dx, dy)))
        r = np.concatenate(rows)
        c = np.concatenate(cols)
        ww = np.concatenate(w)
        n = self.nx * self.ny
        g = coo_matrix((ww, (r, c)), shape=(n, n)).tocsr()
        dist, pred = dijkstra(g, directed=False, indices=sid, return_predecessors=True)
        self._dist, self._pred, self._source = dist, pred, sid

    def distance(self, start: tuple[float, float], goal: tuple[float, float]) -> float:
        """Path length from ``start`` to ``goal`` (inf: no path)."""
        if not self.is_free(goal):
            return math.inf
        self._solve(start)
        g = self.cell(goal)
        return float(self._dist[g[0] * self.ny + g[1]])  # type: ignore[index]

    def path(self, start: tuple[float, float], goal: tuple[float, float]) -> Path2D | None:
        if math.isinf(self.distance(start, goal)):
            return None
        g = self.cell(goal)
        pred = self._pred
        if pred is None:  # pragma: no cover - set by distance()
            return None
        node = g[0] * self.ny + g[1]
        cells = []
        while node >= 0 and node != self._source:
            cells.append(divmod(int(node), self.ny))
            node = int(pred[node])
        cells.append(divmod(int(self._source or 0), self.ny))
        pts = [tuple(start), *[self.center(c) for c in reversed(cells)][1:-1], tuple(goal)]
        return Path2D(tuple((float(x), float(y)) for x, y in self._shortcut(pts)))

    def segment_free(self, a: tuple[float, float], b: tuple[float, float]) -> bool:
        """Whether the straight segment from ``a`` to ``b`` stays on free cells (its ends
        excepted: the robot's own cell may be inside an inflated margin after an error)."""
        n = max(2, int(math.hypot(b[0] - a[0], b[1] - a[1]) / (self.res / 2)) + 1)
        for t in np.linspace(0.0, 1.0, n)[1:-1]:
            if not self.is_free((a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))):
                return False
        return True

    def _shortcut(self, pts: list[tuple[float, float]]) -> list[tuple[float, float]]:
        """Drop the grid's staircase: keep a waypoint only where a straight line to a later
        one would leave the free space."""
        out = [pts[0]]
        i = 0
        while i < len(pts) - 1:
            j = len(pts) - 1
            while j > i + 1 and not self.segment_free(pts[i], pts[j]):
                j -= 1
            out.append(pts[j])
            i = j
        return out

    def invalidate(self) -> None:
        self._dist = None
        self._source = None
