"""Grasp candidates sampled on an object's point cloud, for ``graspable``.

CPU only, no network (DESIGN.md §3: Dex-Net's antipodal sampler, GPD's hand, graspnetAPI's
score). For each approach direction — from above, and horizontally from where the robot
stands (straight and ±30°) — the object's cloud, voxel-downsampled, is projected onto the
plane across the approach: the hand closes in that plane, and a one-view cloud's silhouette
there is complete even where its back is unseen (Dex-Net 2.0 samples on depth-image edges for
the same reason). On the silhouette's outline:

1. normals by local PCA of the outline points within ``normal_radius``, turned outwards;
2. up to ``max_samples`` seeded contact points; from each a direction drawn inside the
   friction cone (``mu``) around the inward normal, marched across the silhouette to the
   second contact; the pair is kept when both normals lie within the cone of the grasp axis
   (force closure) and its width fits the hand (``HandGeometry.max_width``);
3. each pair becomes a hand pose: the grasp point ``grasp_depth`` behind the first surface
   met along the approach (shallower where that collides), the closing axis along the pair;
4. rejected where the finger or palm boxes hold scene points that are not the object's, or
   where fewer than ``min_inside`` object points lie between the fingers (an empty grasp);
5. scored by the force-closure margin (1 − the larger normal angle / the cone's half-angle),
   the approach (from above for small objects, straight from the robot otherwise) and the
   centring on the object.

:meth:`HandGeometry.from_model` measures the hand from the robot model (Pinocchio): how far
the open fingers reach past the grasping frame, their span across the palm, and how far the
fingertips and thumb travel when the hand closes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ialp.errors import ConfigError

__all__ = ["Grasp", "GraspResult", "HandGeometry", "sample_grasps"]


@dataclass(frozen=True)
class HandGeometry:
    """The hand, in its grasping frame (x out of the palm). ``max_width``: the widest object
    the hand closes around; ``finger_reach``: how far past the grasping point the closed
    fingers stay; ``span``: the fingers' extent across the palm; ``palm_depth``: the palm's
    thickness behind the fingers' base; ``grasp_depth``: how far past the first surface the
    grasping point goes."""

    max_width: float = 0.11
    min_width: float = 0.02
    finger_thickness: float = 0.015
    finger_reach: float = 0.03
    finger_back: float = 0.02
    span: float = 0.06
    palm_depth: float = 0.05
    grasp_depth: float = 0.035
    mu: float = 0.5
    source: str = "default"
    centre_by_width: bool = False  # hands on the sides: the centre lies width/2 behind the front

    def __post_init__(self) -> None:
        if not 0 < self.min_width < self.max_width <= 1.0:
            raise ConfigError(
                f"hand: widths must satisfy 0 < min_width < max_width <= 1 m, got "
                f"{self.min_width}, {self.max_width}"
            )
        if not 0 < self.mu < 5:
            raise ConfigError(f"hand: friction coefficient mu must be in (0, 5), got {self.mu}")

    @property
    def cone(self) -> float:
        """The friction cone's half-angle (rad)."""
        return math.atan(self.mu)

    @classmethod
    def from_model(
        cls,
        urdf: str | Path,
        grasp_frame: str,
        hand_prefix: str,
        *,
        wrap: float = 0.75,
        source: str = "",
    ) -> HandGeometry:
        """Measure a hand from its robot's URDF with Pinocchio: fingertips (``*flex_3*``
        links) and thumb tip (``*thumb_flex_2*``) under ``hand_prefix`` with the hand open and
        closed (the closure the simulated hand uses: flex joints 0.79 rad, thumb abduction
        1.2 rad), in ``grasp_frame``. A wrap grasp holds an object up to ``wrap`` of the gap
        the closing fingers and thumb sweep."""
        import pinocchio as pin

        model = pin.buildModelFromUrdf(str(urdf))
        data = model.createData()
        prefix = hand_prefix
        tips = [
            f.name
            for f in model.frames
            if f.name.startswith(prefix)
            and f.name.endswith("_link")
            and ("flex_3" in f.name or "thumb_flex_2" in f.name)
        ]
        if not tips:
            raise ConfigError(f"{urdf}: no fingertip links under {prefix!r} in the model")
        if not model.existFrame(grasp_frame):
            raise ConfigError(f"{urdf}: no frame {grasp_frame!r} in the model")
        grasp = model.getFrameId(grasp_frame)
        where = {}
        for c in (0.0, 1.0):
            q = pin.neutral(model)
            for j, name in enumerate(model.names):
                if not name.startswith(prefix) or j == 0:
                    continue
                iq = model.joints[j].idx_q
                if "flex" in name or "virtual" in name:
                    q[iq] = 0.79 * c
                elif name.endswith("thumb_abd_joint"):
                    q[iq] = 1.2 * c
            pin.framesForwardKinematics(model, data, q)
            G = data.oMf[grasp]
            where[c] = {
                t: np.array(G.actInv(data.oMf[model.getFrameId(t)]).translation) for t in tips
            }
        travel = {t: float(np.linalg.norm(where[1.0][t] - where[0.0][t])) for t in tips}
        thumb = max((v for t, v in travel.items() if "thumb" in t), default=0.0)
        finger = max((v for t, v in travel.items() if "thumb" not in t), default=0.0)
        opened = np.array(list(where[0.0].values()))
        closed = np.array(list(where[1.0].values()))
        return cls(
            max_width=round(wrap * (finger + thumb), 4),
            finger_reach=round(float(closed[:, 0].max()) + 0.035, 4),
            finger_back=round(max(0.01, -float(closed[:, 0].min())), 4),
            span=round(float(np.ptp(opened[:, 2])) / 2, 4),
            source=source or f"{Path(urdf).stem}:{prefix}*",
        )


@dataclass(frozen=True)
class Grasp:
    """A hand pose on an object (world frame): the grasping point, the approach axis (the
    palm's outward x) and the closing axis; its width, force-closure margin and score."""

    position: tuple[float, float, float]
    approach: tuple[float, float, float]
    closing: tuple[float, float, float]
    width: float
    margin: float
    score: float
    kind: str  # "top" | "side"
    depth: float

    def summary(self) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "position": [round(v, 3) for v in self.position],
            "approach": [round(v, 2) for v in self.approach],
            "width_m": round(self.width, 3),
            "margin": round(self.margin, 2),
            "score": round(self.score, 3),
        }


@dataclass(frozen=True)
class GraspResult:
    grasps: tuple[Grasp, ...]
    points: int  # object points after downsampling
    pairs: int  # antipodal pairs found
    rejected: dict[str, int] = field(default_factory=dict)
    reason: str = ""

    @property
    def best(self) -> Grasp | None:
        return self.grasps[0] if self.grasps else None


def _downsample(points: np.ndarray, size: float) -> np.ndarray:
    if not len(points):
        return points
    k = np.floor(points / size).astype(np.int64)
    _, first, inv = np.unique(k, axis=0, return_index=True, return_inverse=True)
    inv = inv.ravel()
    sums = np.zeros((len(first), 3))
    np.add.at(sums, inv, points)
    return sums / np.bincount(inv, minlength=len(first))[:, None]


def _outline(uv: np.ndarray, res: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, Any]:
    """Rasterise projected points; return the mask, its origin, the outline pixels and a
    KD-tree over them."""
    from scipy import ndimage
    from scipy.spatial import cKDTree

    lo = uv.min(0) - 3 * res
    ij = np.floor((uv - lo) / res).astype(int)
    shape = ij.max(0) + 4
    mask = np.zeros(shape, bool)
    mask[ij[:, 0], ij[:, 1]] = True
    mask = ndimage.binary_closing(mask, iterations=2)
    mask = ndimage.binary_fill_holes(mask)
    edge = mask & ~ndimage.binary_erosion(mask)
    px = np.argwhere(edge)
    return mask, lo, px, cKDTree(px) if len(px) else None


def _normals2d(px: np.ndarray, tree: Any, mask: np.ndarray, k: int) -> np.ndarray:
    """Outward unit normals of outline pixels by local PCA over their ``k`` nearest outline
    neighbours (batched)."""
    k = int(min(max(3, k), len(px)))
    _, nb = tree.query(px, k=k)
    q = px[nb].astype(float)
    q -= q.mean(1, keepdims=True)
    cov = np.einsum("nki,nkj->nij", q, q)
    _, vecs = np.linalg.eigh(cov)
    n = vecs[:, :, 0]
    probe = np.round(px + 2.0 * n).astype(int)
    inb = (probe[:, 0] >= 0) & (probe[:, 0] < mask.shape[0]) & (probe[:, 1] >= 0)
    inb &= probe[:, 1] < mask.shape[1]
    inside = np.zeros(len(px), bool)
    inside[inb] = mask[probe[inb, 0], probe[inb, 1]]
    return np.where(inside[:, None], -n, n)


def sample_grasps(
    obj: np.ndarray,
    scene: np.ndarray | None = None,
    hand: HandGeometry | None = None,
    *,
    robot_xy: tuple[float, float] | None = None,
    voxel: float = 0.005,
    res: float = 0.005,
    normal_radius: float = 0.012,
    max_samples: int = 60,
    min_points: int = 10,
    min_inside: int = 3,
    seed: int = 0,
    keep: int = 10,
) -> GraspResult:
    """Grasps on the object cloud ``obj`` (N x 3, world) among the other scene points
    ``scene`` (M x 3, world, the object's own points left out); see the module docstring."""
    hand = hand or HandGeometry()
    obj = np.asarray(obj, float).reshape(-1, 3)
    obj = obj[np.all(np.isfinite(obj), axis=1)]
    scene = np.zeros((0, 3)) if scene is None else np.asarray(scene, float).reshape(-1, 3)
    pts = _downsample(obj, voxel)
    if len(pts) < min_points:
        return GraspResult((), len(pts), 0, reason=f"{len(pts)} object points (< {min_points})")
    rng = np.random.default_rng(seed)
    centre = pts.mean(0)
    lo, hi = pts.min(0), pts.max(0)
    approaches: list[tuple[str, np.ndarray]] = [("top", np.array([0.0, 0.0, -1.0]))]
    if robot_xy is not None:
        d = centre[:2] - np.asarray(robot_xy, float)
        if np.linalg.norm(d) > 1e-6:
            base = math.atan2(d[1], d[0])
            for off in (0.0, math.radians(30), -math.radians(30)):
                a = np.array([math.cos(base + off), math.sin(base + off), 0.0])
                approaches.append(("side", a))
            # along the object's long horizontal axis (closing across its narrow side), from
            # the end that faces the robot
            xy = pts[:, :2] - pts[:, :2].mean(0)
            w, vecs = np.linalg.eigh(xy.T @ xy)
            if w[1] > 4 * max(w[0], 1e-12):
                major = vecs[:, 1] if vecs[:, 1] @ d >= 0 else -vecs[:, 1]
                approaches.append(("side", np.array([major[0], major[1], 0.0])))
    # scene points near the object only
    margin = hand.max_width + hand.palm_depth + 0.1
    near = np.all((scene >= lo - margin) & (scene <= hi + margin), axis=1)
    scene = scene[near]
    cone = hand.cone
    found: list[Grasp] = []
    rejected = {"collision": 0, "empty": 0, "width": 0, "friction": 0}
    pairs = 0
    for idx, (kind, a) in enumerate(approaches):
        u = np.cross(a, [0.0, 0.0, 1.0]) if kind == "side" else np.array([1.0, 0.0, 0.0])
        u /= np.linalg.norm(u)
        v = np.cross(a, u)
        uv = np.stack([pts @ u, pts @ v], 1)
        mask, origin, px, tree = _outline(uv, res)
        if tree is None or len(px) < 6:
            continue
        normals = _normals2d(px, tree, mask, round(math.pi * (normal_radius / res)))
        picks = rng.choice(len(px), size=min(max_samples, len(px)), replace=False)
        n1 = normals[picks]
        t = rng.uniform(-cone, cone, len(picks)) * 0.7
        c, s = np.cos(t), np.sin(t)
        d = -np.stack([c * n1[:, 0] - s * n1[:, 1], s * n1[:, 0] + c * n1[:, 1]], 1)
        # march across the silhouette to where it ends
        steps = np.arange(1, int(hand.max_width / res) + 3)
        ray = np.round(px[picks][:, None, :] + steps[None, :, None] * d[:, None, :]).astype(int)
        inb = (ray[..., 0] >= 0) & (ray[..., 0] < mask.shape[0]) & (ray[..., 1] >= 0)
        inb &= ray[..., 1] < mask.shape[1]
        ins = np.zeros(inb.shape, bool)
        ins[inb] = mask[ray[..., 0][inb], ray[..., 1][inb]]
        exits = np.argmax(~ins, axis=1)
        closed = ins.all(axis=1)
        before = len(found)
        for r, i in enumerate(picks):
            if len(found) - before >= keep:  # enough from this approach
                break
            k = int(exits[r])
            if closed[r]:
                rejected["width"] += 1
                continue
            if k == 0:
                continue
            _dist, j = tree.query(ray[r, k - 1])
            n2 = normals[j]
            g = (px[j] - px[i]).astype(float)
            width = float(np.linalg.norm(g)) * res
            if width < hand.min_width or width > hand.max_width:
                rejected["width"] += 1
                continue
            g /= np.linalg.norm(g)
            a1 = math.acos(np.clip(-n1[r] @ g, -1, 1))
            a2 = math.acos(np.clip(n2 @ g, -1, 1))
            if max(a1, a2) > cone:
                rejected["friction"] += 1
                continue
            pairs += 1
            mid = origin + ((px[i] + px[j]) / 2 + 0.5) * res
            closing = g[0] * u + g[1] * v
            b = np.cross(a, closing)
            grasp = _place_hand(pts, scene, hand, a, closing, b, mid, u, v, width, min_inside)
            if isinstance(grasp, str):
                rejected[grasp] += 1
                continue
            pos, depth = grasp
            margin_fc = 1.0 - max(a1, a2) / cone
            found.append(
                Grasp(
                    tuple(float(x) for x in pos),
                    tuple(float(x) for x in a),
                    tuple(float(x) for x in closing),
                    width,
                    margin_fc,
                    _score(kind, margin_fc, pos, centre, hi - lo, off_axis=idx > 1),
                    kind,
                    depth,
                )
            )
    found.sort(key=lambda g: -g.score)
    reason = "" if found else _why(rejected, pairs)
    return GraspResult(tuple(_distinct(found, keep)), len(pts), pairs, rejected, reason)


def _place_hand(
    pts: np.ndarray,
    scene: np.ndarray,
    hand: HandGeometry,
    a: np.ndarray,
    g: np.ndarray,
    b: np.ndarray,
    mid: np.ndarray,
    u: np.ndarray,
    v: np.ndarray,
    width: float,
    min_inside: int,
) -> tuple[np.ndarray, float] | str:
    """The grasping point for a pair at ``mid`` (u, v coordinates): behind the first surface
    along ``a`` inside the fingers' span, as deep as the fingers and palm stay free."""
    rel = pts - (mid[0] * u + mid[1] * v)
    across = rel @ g
    side = rel @ b
    column = (np.abs(across) <= width / 2 + 0.005) & (np.abs(side) <= hand.span)
    if column.sum() < min_inside:
        return "empty"
    along = pts[column] @ a
    first, last = float(along.min()), float(along.max())
    extent = last - first
    axis_point = mid[0] * u + mid[1] * v
    if hand.centre_by_width:  # a one-view cloud shows the front: assume depth ≈ width
        pos = axis_point + a * (first + width / 2)
        return (pos, width / 2) if _clear(scene, hand, pos, a, g, b, width) else "collision"
    for depth in (hand.grasp_depth, 0.025, 0.015):
        depth = min(depth, max(0.005, extent / 2))
        pos = axis_point + a * (first + depth)
        if _clear(scene, hand, pos, a, g, b, width):
            return pos, depth
    return "collision"


def _clear(
    scene: np.ndarray,
    hand: HandGeometry,
    pos: np.ndarray,
    a: np.ndarray,
    g: np.ndarray,
    b: np.ndarray,
    width: float,
) -> bool:
    if not len(scene):
        return True
    rel = scene - pos
    x, y, z = rel @ a, rel @ g, rel @ b
    in_z = np.abs(z) <= hand.span
    fingers = (
        in_z
        & (x >= -hand.finger_back)
        & (x <= hand.finger_reach)
        & (np.abs(y) >= width / 2)
        & (np.abs(y) <= width / 2 + hand.finger_thickness)
    )
    between = in_z & (x >= -hand.finger_back) & (x <= hand.finger_reach) & (np.abs(y) < width / 2)
    palm = (
        in_z
        & (x < -hand.finger_back)
        & (x >= -hand.finger_back - hand.palm_depth)
        & (np.abs(y) <= width / 2 + hand.finger_thickness)
    )
    return int(fingers.sum() + palm.sum() + between.sum()) <= 2


def _score(
    kind: str, margin: float, pos: np.ndarray, centre: np.ndarray, size: np.ndarray, off_axis: bool
) -> float:
    """Force-closure margin, approach preference and centring, weighted 0.5 / 0.3 / 0.2."""
    tall = size[2] > 1.2 * max(size[0], size[1])
    if kind == "top":
        approach = 0.6 if tall else 1.0
    else:
        approach = (1.0 if tall else 0.7) * (0.8 if off_axis else 1.0)
    off = float(np.linalg.norm((pos - centre)[:2] if kind == "top" else (pos - centre)[2:]))
    centring = max(0.0, 1.0 - off / max(0.05, float(size.max()) / 2))
    return 0.5 * margin + 0.3 * approach + 0.2 * centring


def _distinct(grasps: list[Grasp], keep: int) -> list[Grasp]:
    out: list[Grasp] = []
    for g in grasps:
        if all(
            np.linalg.norm(np.subtract(g.position, o.position)) > 0.01 or g.approach != o.approach
            for o in out
        ):
            out.append(g)
        if len(out) >= keep:
            break
    return out


def _why(rejected: dict[str, int], pairs: int) -> str:
    if not pairs:
        return (
            "no antipodal pair fits the hand "
            f"({rejected['width']} too wide or open, {rejected['friction']} outside the cone)"
        )
    return (
        f"every pair collides or is empty ({rejected['collision']} collide, "
        f"{rejected['empty']} empty)"
    )
