"""Free top surfaces of a receptacle from its point cloud, for ``placeable``.

The receptacle's points are histogrammed by height; a height bin whose points spread over at
least ``min_area`` is a horizontal surface (a table's top, each board of a shelf, a drawer's
bottom). Each is refined by a least-squares plane fit of the points within ``plane_tol`` (its
tilt and height are evidence), rasterised at ``res`` into a support mask (gaps closed, holes
filled: what stands on it hides the surface below). Every stored point above the plane — the
receptacle's own or another object's — marks its cell as taken when it is lower than the held
object needs (its height plus ``clearance``); a board above limits the clearance in the same
way. A place is free when a disc of the object's footprint radius plus ``margin`` fits on free
support (a distance transform). The release point is the free place nearest where the hand
works best (``prefer``: a point in the world, e.g. ahead and right of the base), at the plane's
height. Nothing here reads a simulator's state.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["Surface", "SurfaceResult", "free_surface"]


@dataclass(frozen=True)
class Surface:
    height: float
    tilt_deg: float
    area: float  # m² of support seen
    free_area: float  # m² where the footprint fits
    clearance: float  # m above the release point (inf: nothing above)


@dataclass(frozen=True)
class SurfaceResult:
    release: tuple[float, float, float] | None
    surfaces: tuple[Surface, ...] = ()
    chosen: Surface | None = None
    reason: str = ""
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.release is not None


def _hull_mask(ij: np.ndarray, shape: np.ndarray) -> np.ndarray:
    """The cells inside the convex hull of the plane's cells (a board or table top is convex;
    a far, grazing view leaves gaps between its points)."""
    from scipy.spatial import ConvexHull, QhullError

    mask = np.zeros(shape, bool)
    mask[ij[:, 0], ij[:, 1]] = True
    uniq = np.unique(ij, axis=0).astype(float)
    if len(uniq) < 4:
        return mask
    try:
        hull = ConvexHull(uniq)
    except QhullError:  # all cells on a line
        return mask
    g = np.argwhere(np.ones(shape, bool)).astype(float)
    inside = np.all(g @ hull.equations[:, :2].T + hull.equations[:, 2] <= 0.5, axis=1)
    return mask | inside.reshape(shape)


def free_surface(
    receptacle: np.ndarray,
    scene: np.ndarray | None,
    footprint: float,
    height: float,
    *,
    prefer: np.ndarray | None = None,
    res: float = 0.02,
    plane_tol: float = 0.015,
    min_area: float = 0.015,
    min_points: int = 20,
    clearance: float = 0.03,
    margin: float = 0.02,
    max_height: float = 1.3,
    max_tilt_deg: float = 10.0,
) -> SurfaceResult:
    """The free top surfaces of ``receptacle`` (N x 3, world) among ``scene`` points (M x 3,
    world, may include the receptacle's) for an object of ``footprint`` radius and ``height``
    (m); see the module docstring."""
    from scipy import ndimage

    pts = np.asarray(receptacle, float).reshape(-1, 3)
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    if len(pts) < min_points:
        return SurfaceResult(None, reason=f"{len(pts)} receptacle points (< {min_points})")
    others = np.zeros((0, 3)) if scene is None else np.asarray(scene, float).reshape(-1, 3)
    every = np.concatenate([pts, others])
    zbin = 0.01
    zi = np.floor(pts[:, 2] / zbin).astype(int)
    levels: list[float] = []
    for b in np.unique(zi):
        sel = np.abs(zi - b) <= 0
        if sel.sum() < min_points:
            continue
        cells = np.unique(np.floor(pts[sel, :2] / res).astype(int), axis=0)
        if len(cells) * res * res >= min_area:
            z = float(np.median(pts[sel, 2]))
            if not levels or z - levels[-1] > 2 * plane_tol:
                levels.append(z)
            elif sel.sum() > 0:  # the denser of two adjacent bins
                levels[-1] = max(levels[-1], z)
    surfaces: list[Surface] = []
    best: tuple[float, np.ndarray, Surface] | None = None
    pool: list[tuple[float, np.ndarray]] = []
    why = []
    for z0 in levels:
        if z0 > max_height:
            why.append(f"surface at {z0:.2f} m is above the hand's working height")
            continue
        inl = pts[np.abs(pts[:, 2] - z0) <= plane_tol]
        A = np.c_[inl[:, 0], inl[:, 1], np.ones(len(inl))]
        coef, *_ = np.linalg.lstsq(A, inl[:, 2], rcond=None)
        tilt = float(np.degrees(np.arctan(np.hypot(coef[0], coef[1]))))
        if tilt > max_tilt_deg:
            why.append(f"surface at {z0:.2f} m tilts {tilt:.0f}°")
            continue
        z = float(np.median(inl[:, 2]))
        lo = inl[:, :2].min(0) - res
        ij = np.floor((inl[:, :2] - lo) / res).astype(int)
        shape = ij.max(0) + 2
        support = _hull_mask(ij, shape)
        # what stands above: lowest point over each cell
        above = every[(every[:, 2] > z + plane_tol) & (every[:, 2] < z + 1.5)]
        aij = np.floor((above[:, :2] - lo) / res).astype(int)
        ok = np.all((aij >= 0) & (aij < shape), axis=1)
        low = np.full(shape, np.inf)
        np.minimum.at(low, (aij[ok, 0], aij[ok, 1]), above[ok, 2] - z)
        free = support & (low >= height + clearance)
        dist = ndimage.distance_transform_edt(free) * res
        fits = dist >= footprint + margin
        area = float(support.sum()) * res * res
        free_area = float(fits.sum()) * res * res
        if not fits.any():
            surfaces.append(Surface(round(z, 3), round(tilt, 1), round(area, 3), 0.0, 0.0))
            why.append(
                f"no free {2 * (footprint + margin):.2f} m place on the surface at {z:.2f} m"
            )
            continue
        cand = np.argwhere(fits)
        xy = lo + (cand + 0.5) * res
        if prefer is not None:
            cost = np.hypot(xy[:, 0] - prefer[0], xy[:, 1] - prefer[1]) + abs(z - prefer[2])
        else:  # the middle of the free part
            cost = -dist[cand[:, 0], cand[:, 1]]
        k = int(np.argmin(cost))
        for j in np.argsort(cost, kind="stable")[:200]:
            pool.append((float(cost[j]), np.array([xy[j, 0], xy[j, 1], z])))
        room = low[cand[k, 0], cand[k, 1]]
        surf = Surface(
            round(z, 3), round(tilt, 1), round(area, 3), round(free_area, 3), float(room)
        )
        surfaces.append(surf)
        if best is None or cost[k] < best[0]:
            best = (float(cost[k]), np.array([xy[k, 0], xy[k, 1], z]), surf)
    if best is None:
        reason = "; ".join(why) or "no horizontal surface in the receptacle's points"
        return SurfaceResult(None, tuple(surfaces), reason=reason)
    rel = tuple(float(v) for v in best[1])
    pool.sort(key=lambda t: t[0])
    spots: list[np.ndarray] = []
    for _c, p in pool:  # the next places to try, 5 cm apart
        if all(np.linalg.norm(p - q) >= 0.05 for q in spots):
            spots.append(p)
        if len(spots) >= 6:
            break
    extra = {"candidates": [tuple(float(v) for v in p) for p in spots]}
    return SurfaceResult(rel, tuple(surfaces), best[2], extra=extra)
