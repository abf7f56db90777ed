"""An occupancy grid from the voxel map, navigation goals near an object, and A*.

The grid covers the robot's height band: a cell is occupied when voxels between ``band`` heights
were hit at least ``min_hits`` times there, seen when any voxel (the floor included) was, and
blocked when it lies within the base's radius of an occupied cell — or, with
``unseen_blocked``, when nothing was ever seen there (OK-Robot's conservative mode). A goal for
an object is a free cell near its mapped points, facing them, pushed back from them (``standoff``)
and away from obstacles; A* is 8-connected with an obstacle-proximity cost, and its path is
shortened by line-of-sight shortcuts. This is what the robot knows, not the simulator's truth.
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ialp.errors import ConfigError
from ialp.grounding.voxels import VoxelMap

__all__ = ["GoalPose", "Occupancy", "PlannedPath"]

_SQRT2 = math.sqrt(2.0)


@dataclass(frozen=True)
class GoalPose:
    x: float
    y: float
    yaw: float
    distance: float  # from the object's nearest mapped point, metres


@dataclass(frozen=True)
class PlannedPath:
    points: tuple[tuple[float, float], ...]
    length: float
    goal: GoalPose
    expanded: int  # A* nodes expanded


class Occupancy:
    """See the module docstring."""

    def __init__(
        self,
        extent: tuple[float, float, float, float],
        cell: float = 0.05,
        *,
        band: tuple[float, float] = (0.05, 1.6),
        min_hits: float = 2.0,
        robot_radius: float = 0.33,
        unseen_blocked: bool = True,
        proximity_cells: int = 3,
        proximity_weight: float = 0.3,
    ) -> None:
        if cell <= 0 or extent[1] <= extent[0] or extent[3] <= extent[2]:
            raise ConfigError(f"occupancy grid: bad extent {extent} or cell {cell}")
        self.extent = extent
        self.cell = cell
        self.band = band
        self.min_hits = min_hits
        self.robot_radius = robot_radius
        self.unseen_blocked = unseen_blocked
        self.proximity_cells = proximity_cells
        self.proximity_weight = proximity_weight
        self.nx = round((extent[1] - extent[0]) / cell)
        self.ny = round((extent[3] - extent[2]) / cell)
        self.occupied = np.zeros((self.nx, self.ny), bool)
        self.seen = np.zeros((self.nx, self.ny), bool)
        self.blocked = np.ones((self.nx, self.ny), bool)
        self.clearance = np.zeros((self.nx, self.ny))
        self._reach: tuple[tuple[int, int], np.ndarray] | None = None

    # --- building ----------------------------------------------------------------------------
    def update(self, vmap: VoxelMap, traversed: Sequence[tuple[float, float]] = ()) -> None:
        """Rebuild from the map; ``traversed`` are base positions the robot stood at (the floor
        under and around it, which its camera cannot see, is known to be free)."""
        from scipy.ndimage import distance_transform_edt

        pts = vmap.points()
        hits = vmap.hits
        self.occupied[:] = False
        self.seen[:] = False
        if len(pts):
            i, j, inside = self._cells(pts)
            self.seen[i[inside], j[inside]] = True
            band = inside & (pts[:, 2] >= self.band[0]) & (pts[:, 2] <= self.band[1])
            counts = np.zeros((self.nx, self.ny))
            np.add.at(counts, (i[band], j[band]), hits[band])
            self.occupied = counts >= self.min_hits
        r = math.ceil(self.robot_radius / self.cell)
        for x, y in traversed:
            ci, cj = self.cell_of((x, y))
            self.seen[max(0, ci - r) : ci + r + 1, max(0, cj - r) : cj + r + 1] = True
        if self.occupied.any():
            self.clearance = distance_transform_edt(~self.occupied) * self.cell
        else:  # nothing seen in the band: no obstacle anywhere
            self.clearance = np.full(self.occupied.shape, np.inf)
        self.blocked = self.clearance <= self.robot_radius
        if self.unseen_blocked:
            from scipy.ndimage import binary_dilation

            # a cell counts as seen if the floor or anything was seen within one cell of it
            seen = binary_dilation(self.seen, iterations=1)
            self.blocked |= ~seen
        self._reach = None  # the flood fill from the last start, stale now

    def _cells(self, pts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        i = np.floor((pts[:, 0] - self.extent[0]) / self.cell).astype(int)
        j = np.floor((pts[:, 1] - self.extent[2]) / self.cell).astype(int)
        inside = (i >= 0) & (i < self.nx) & (j >= 0) & (j < self.ny)
        return np.clip(i, 0, self.nx - 1), np.clip(j, 0, self.ny - 1), inside

    def cell_of(self, xy: tuple[float, float] | np.ndarray) -> tuple[int, int]:
        return (
            math.floor((xy[0] - self.extent[0]) / self.cell),
            math.floor((xy[1] - self.extent[2]) / self.cell),
        )

    def center(self, c: tuple[int, int]) -> tuple[float, float]:
        return (
            self.extent[0] + (c[0] + 0.5) * self.cell,
            self.extent[2] + (c[1] + 0.5) * self.cell,
        )

    def inside(self, c: tuple[int, int]) -> bool:
        return 0 <= c[0] < self.nx and 0 <= c[1] < self.ny

    def free(self, c: tuple[int, int]) -> bool:
        return self.inside(c) and not self.blocked[c]

    # --- goals and paths ---------------------------------------------------------------------
    def goals(
        self,
        target: np.ndarray,
        *,
        standoff: float = 0.62,
        lateral: float = 0.0,
        reach: tuple[float, float] = (0.35, 1.1),
        from_centre: bool = False,
    ) -> list[GoalPose]:
        """Free cells from which the object (its mapped points ``target``, N x 3) is within
        ``reach`` of the base, best first: near ``standoff`` and far from obstacles, heading so
        that the object lies ``lateral`` metres to the left (negative: right). With
        ``from_centre`` (a small object) the standoff and the heading refer to the points'
        centre, else (furniture) to the nearest point."""
        if not len(target):
            return []
        xy = np.asarray(target, float)[:, :2]
        lo, hi = xy.min(0) - reach[1], xy.max(0) + reach[1]
        c0, c1 = self.cell_of(lo), self.cell_of(hi)
        xs = np.arange(max(0, c0[0]), min(self.nx, c1[0] + 1))
        ys = np.arange(max(0, c0[1]), min(self.ny, c1[1] + 1))
        if not len(xs) or not len(ys):
            return []
        gx, gy = np.meshgrid(xs, ys, indexing="ij")
        free = ~self.blocked[gx, gy]
        gx, gy = gx[free], gy[free]
        if not len(gx):
            return []
        cx = self.extent[0] + (gx + 0.5) * self.cell
        cy = self.extent[2] + (gy + 0.5) * self.cell
        from scipy.spatial import cKDTree

        d, nearest = cKDTree(xy).query(np.stack([cx, cy], 1))
        ok = (d >= reach[0]) & (d <= reach[1])
        if not ok.any():
            return []
        cx, cy, d, gx, gy, nearest = cx[ok], cy[ok], d[ok], gx[ok], gy[ok], nearest[ok]
        clear = self.clearance[gx, gy]
        centre = xy.mean(0)
        ref = np.hypot(cx - centre[0], cy - centre[1]) if from_centre else d
        cost = np.abs(ref - standoff) + 0.2 * np.maximum(0.0, 0.6 - clear)
        order = np.argsort(cost, kind="stable")
        out = []
        for k in order[:200]:
            # face a small object's centre, or the nearest point of a large one (square on
            # to a table's edge rather than askew towards its middle)
            aim = centre if from_centre else xy[nearest[k]]
            dist = math.hypot(aim[0] - cx[k], aim[1] - cy[k])
            turn = math.asin(max(-1.0, min(1.0, lateral / max(dist, 1e-6))))
            yaw = math.atan2(aim[1] - cy[k], aim[0] - cx[k]) - turn
            out.append(GoalPose(float(cx[k]), float(cy[k]), yaw, float(d[k])))
        return out

    def astar(
        self, start: tuple[float, float], goal: tuple[float, float]
    ) -> tuple[list[tuple[int, int]], int] | None:
        """Cells from ``start`` to ``goal`` (8-connected, octile heuristic, step cost = length
        + proximity penalty), and the nodes expanded; ``None`` without a path. The start cell
        is never refused (after drift the base may stand in an inflated margin)."""
        s, g = self.cell_of(start), self.cell_of(goal)
        if not self.inside(s) or not self.free(g):
            return None
        pen = (
            self.proximity_weight
            * np.clip(
                (self.proximity_cells * self.cell - self.clearance + self.robot_radius)
                / (self.proximity_cells * self.cell),
                0.0,
                1.0,
            )
        ).tolist()  # nested lists: indexing them is ~10x faster than numpy scalars
        blocked = self.blocked.tolist()
        nx, ny, cell = self.nx, self.ny, self.cell
        openq: list[tuple[float, float, tuple[int, int]]] = [(0.0, 0.0, s)]
        came: dict[tuple[int, int], tuple[int, int]] = {}
        cost = {s: 0.0}
        expanded = 0
        steps = [
            (1, 0, 1.0),
            (-1, 0, 1.0),
            (0, 1, 1.0),
            (0, -1, 1.0),
            (1, 1, _SQRT2),
            (1, -1, _SQRT2),
            (-1, 1, _SQRT2),
            (-1, -1, _SQRT2),
        ]
        while openq:
            _, gc, c = heapq.heappop(openq)
            if c == g:
                path = [c]
                while c in came:
                    c = came[c]
                    path.append(c)
                return path[::-1], expanded
            if gc > cost.get(c, math.inf):
                continue
            expanded += 1
            for dx, dy, w in steps:
                n0, n1 = c[0] + dx, c[1] + dy
                if not (0 <= n0 < nx and 0 <= n1 < ny) or blocked[n0][n1]:
                    continue
                n = (n0, n1)
                nc = gc + (w + pen[n0][n1]) * cell
                if nc < cost.get(n, math.inf):
                    cost[n] = nc
                    came[n] = c
                    h = self.cell * (
                        max(abs(g[0] - n[0]), abs(g[1] - n[1]))
                        + (_SQRT2 - 1) * min(abs(g[0] - n[0]), abs(g[1] - n[1]))
                    )
                    heapq.heappush(openq, (nc + h, nc, n))
        return None

    def line_free(self, a: tuple[int, int], b: tuple[int, int]) -> bool:
        """Bresenham's line from cell ``a`` to ``b`` stays on free cells (``a`` excepted)."""
        x0, y0 = a
        x1, y1 = b
        dx, dy = abs(x1 - x0), -abs(y1 - y0)
        sx, sy = (1 if x0 < x1 else -1), (1 if y0 < y1 else -1)
        err = dx + dy
        while (x0, y0) != (x1, y1):
            e2 = 2 * err
            if e2 >= dy:
                err += dy
                x0 += sx
            if e2 <= dx:
                err += dx
                y0 += sy
            if not self.free((x0, y0)):
                return False
        return True

    def reachable_cells(self, start: tuple[float, float]) -> np.ndarray:
        """Which free cells an 8-connected path from ``start`` reaches (one flood fill per
        start and grid, so that A* only ever runs towards a goal it can reach)."""
        from scipy.ndimage import label

        s = self.cell_of(start)
        if self._reach is not None and self._reach[0] == s:
            return self._reach[1]
        free = ~self.blocked
        if self.inside(s):
            free[s] = True
        labels, _ = label(free, structure=np.ones((3, 3), bool))
        reach = labels == labels[s] if self.inside(s) and labels[s] else np.zeros_like(free)
        self._reach = (s, reach)
        return reach

    def plan(
        self, start: tuple[float, float], target: np.ndarray, **goal_kw: float
    ) -> PlannedPath | None:
        """The path to the best reachable goal pose for an object's mapped points."""
        reach = self.reachable_cells(start)
        goals = [g for g in self.goals(target, **goal_kw) if reach[self.cell_of((g.x, g.y))]]
        for goal in goals[:3]:
            found = self.astar(start, (goal.x, goal.y))
            if found is None:
                continue
            cells, expanded = found
            keep = [cells[0]]
            i = 0
            while i < len(cells) - 1:  # line-of-sight shortcuts
                j = len(cells) - 1
                while j > i + 1 and not self.line_free(cells[i], cells[j]):
                    j -= 1
                keep.append(cells[j])
                i = j
            pts = [tuple(start), *[self.center(c) for c in keep[1:-1]], (goal.x, goal.y)]
            length = float(sum(math.dist(a, b) for a, b in itertools.pairwise(pts)))
            return PlannedPath(tuple((float(x), float(y)) for x, y in pts), length, goal, expanded)
        return None
