"""A reachability map of one arm (torso lift included), and its inversion for base poses.

Joint configurations are drawn uniformly inside the joint limits; forward kinematics puts the
grasping frame in the base frame (``base_footprint``) and each pose is binned in 6D: a position
voxel (``voxel`` metres) and an orientation bin — the approach axis (the grasping frame's x,
out of the palm) by azimuth and elevation, and the roll about it (DESIGN.md §3: Zacharias 2007,
Vahrenkamp 2013, the sampled TIAGo++ maps: 5 cm positions, π/8 angles). Every cell keeps how
often a sample fell in it and the best Yoshikawa manipulability ``sqrt(det(J Jᵀ))`` seen there.

Forward kinematics is vectorised: the chain of joint placements and axes is read once from the
Pinocchio model (:class:`Chain`) and the transforms of a million samples are multiplied in
numpy, with the geometric Jacobian from the joint axes and origins. The cells are stored sparse
(sorted cell ids), so a lookup is a binary search for many poses at once.

The map is cached in a file keyed by the robot model's URDF, the arm and the parameters
(:func:`load_or_build`); a file that cannot be read, or that was built from another model or
other parameters, is rebuilt with a log message.

:func:`base_poses` inverts the map: candidate base poses around a target are scored by the
map's answer for the target seen from each of them, which proposes where ``adjust`` drives.
"""

from __future__ import annotations

import hashlib
import json
import logging
import math
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ialp.errors import ConfigError

log = logging.getLogger(__name__)

__all__ = [
    "Chain",
    "ReachParams",
    "ReachabilityMap",
    "base_poses",
    "cache_dir",
    "load_or_build",
]

#: Bumped when the way a map is computed changes (old cache files are then stale).
FORMAT = 2


@dataclass(frozen=True)
class ReachParams:
    """How a map is sampled and binned. ``extent`` bounds the positions (base frame, metres:
    x, y, z ranges); poses outside it are not stored. Approach azimuth bins are centred on
    straight ahead, elevation bins on horizontal and on straight down/up (9 bins: π/8 apart)."""

    samples: int = 2_000_000
    voxel: float = 0.05
    azimuth_bins: int = 16
    elevation_bins: int = 9
    roll_bins: int = 16
    seed: int = 0
    extent: tuple[tuple[float, float], ...] = ((-0.8, 1.4), (-1.4, 1.4), (0.0, 2.0))

    def __post_init__(self) -> None:
        if self.samples < 1000:
            raise ConfigError(f"reachability map: samples must be >= 1000, got {self.samples}")
        if not 0.01 <= self.voxel <= 0.5:
            raise ConfigError(f"reachability map: voxel must be 0.01..0.5 m, got {self.voxel}")
        for name in ("azimuth_bins", "elevation_bins", "roll_bins"):
            if not 1 <= getattr(self, name) <= 64:
                raise ConfigError(f"reachability map: {name} must be 1..64")
        if len(self.extent) != 3 or any(lo >= hi for lo, hi in self.extent):
            raise ConfigError(
                f"reachability map: extent must be 3 (lo, hi) ranges, got {self.extent}"
            )

    @property
    def shape(self) -> tuple[int, int, int]:
        return tuple(math.ceil((hi - lo) / self.voxel) for lo, hi in self.extent)  # type: ignore[return-value]

    @property
    def orientations(self) -> int:
        return self.azimuth_bins * self.elevation_bins * self.roll_bins


class Chain:
    """The serial chain of a (reduced) Pinocchio model from its root to one frame, for batched
    forward kinematics: per joint its placement in the parent (4x4), its kind (``R`` revolute,
    ``P`` prismatic) and unit axis; then the frame's placement in the last joint."""

    def __init__(self, model: Any, frame_id: int) -> None:
        frame = model.frames[frame_id]
        joints = []
        j = int(frame.parentJoint)
        while j > 0:
            joints.append(j)
            j = int(model.parents[j])
        joints.reverse()
        self.placements = np.array([model.jointPlacements[j].homogeneous for j in joints])
        self.kinds: list[str] = []
        axes = []
        self.q_index: list[int] = []
        for j in joints:
            jm = model.joints[j]
            name = jm.shortname()
            if jm.nq != 1:
                raise ConfigError(f"joint {model.names[j]} ({name}) is not a 1-DoF joint")
            kind, axis = _joint_axis(jm, name)
            self.kinds.append(kind)
            axes.append(axis)
            self.q_index.append(int(jm.idx_q))
        self.axes = np.array(axes, float)
        self.tip = np.array(frame.placement.homogeneous)
        self.lower = np.array(model.lowerPositionLimit)[self.q_index]
        self.upper = np.array(model.upperPositionLimit)[self.q_index]

    def fk(self, q: np.ndarray, jacobian: bool = False) -> tuple[np.ndarray, ...]:
        """Frame poses for joint rows ``q`` (N x n): positions (N x 3), rotations (N x 3 x 3)
        and, with ``jacobian``, the manipulability sqrt(det(J Jᵀ)) of each (N,)."""
        q = np.atleast_2d(np.asarray(q, float))
        n = len(q)
        T = np.broadcast_to(np.eye(4), (n, 4, 4)).copy()
        origins, zs = [], []
        for k, (P, kind, axis) in enumerate(
            zip(self.placements, self.kinds, self.axes, strict=True)
        ):
            T = T @ P
            z = T[:, :3, :3] @ axis
            origins.append(T[:, :3, 3].copy())
            zs.append(z)
            T = T @ _motion(kind, axis, q[:, k])
        T = T @ self.tip
        pos, rot = T[:, :3, 3], T[:, :3, :3]
        if not jacobian:
            return pos, rot
        cols = []
        for kind, o, z in zip(self.kinds, origins, zs, strict=True):
            if kind == "R":
                cols.append(np.concatenate([np.cross(z, pos - o), z], axis=1))
            else:
                cols.append(np.concatenate([z, np.zeros_like(z)], axis=1))
        J = np.stack(cols, axis=2)  # N x 6 x n
        det = np.linalg.det(J @ J.transpose(0, 2, 1))
        return pos, rot, np.sqrt(np.clip(det, 0.0, None))


def _joint_axis(jm: Any, name: str) -> tuple[str, np.ndarray]:
    unit = {"X": [1.0, 0, 0], "Y": [0, 1.0, 0], "Z": [0, 0, 1.0]}
    if name[-2:-1] in ("R", "P") and name[-1] in unit and name.startswith("JointModel"):
        return name[-2], np.array(unit[name[-1]])
    if "RevoluteUnaligned" in name:
        return "R", np.asarray(jm.extract().axis, float)
    if "PrismaticUnaligned" in name:
        return "P", np.asarray(jm.extract().axis, float)
    raise ConfigError(f"joint kind {name} is not supported by the batched kinematics")


def _motion(kind: str, axis: np.ndarray, q: np.ndarray) -> np.ndarray:
    n = len(q)
    M = np.broadcast_to(np.eye(4), (n, 4, 4)).copy()
    if kind == "P":
        M[:, :3, 3] = q[:, None] * axis
        return M
    k = axis / np.linalg.norm(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    s, c = np.sin(q)[:, None, None], np.cos(q)[:, None, None]
    M[:, :3, :3] = np.eye(3) + s * K + (1 - c) * (K @ K)
    return M


class ReachabilityMap:
    """A sparse 6D map (see the module docstring): ``cells`` sorted cell ids, ``counts`` the
    samples in each, ``manip`` the best manipulability in each."""

    def __init__(
        self,
        params: ReachParams,
        cells: np.ndarray,
        counts: np.ndarray,
        manip: np.ndarray,
        key: str = "",
        build_seconds: float = 0.0,
    ) -> None:
        self.params = params
        self.cells = np.asarray(cells, np.int64)
        self.counts = np.asarray(counts, np.int64)
        self.manip = np.asarray(manip, np.float32)
        self.key = key
        self.build_seconds = build_seconds
        # cumulative counts: a roll-free query sums a run of consecutive cells
        self._cum = np.concatenate([[0], np.cumsum(self.counts)])

    def __len__(self) -> int:
        return len(self.cells)

    # --- binning ---------------------------------------------------------------------------
    def _position_index(self, pos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        p = self.params
        lo = np.array([e[0] for e in p.extent])
        idx = np.floor((pos - lo) / p.voxel).astype(np.int64)
        shape = np.array(p.shape)
        inside = np.all((idx >= 0) & (idx < shape), axis=1)
        idx = np.clip(idx, 0, shape - 1)
        flat = (idx[:, 0] * shape[1] + idx[:, 1]) * shape[2] + idx[:, 2]
        return flat, inside

    def _direction_index(self, approach: np.ndarray) -> np.ndarray:
        p = self.params
        a = approach / np.maximum(np.linalg.norm(approach, axis=1, keepdims=True), 1e-12)
        az = np.arctan2(a[:, 1], a[:, 0])
        el = np.arcsin(np.clip(a[:, 2], -1.0, 1.0))
        # bins centred on the common approaches: straight ahead, horizontal, straight down
        ia = np.round(az / (2 * math.pi) * p.azimuth_bins).astype(np.int64) % p.azimuth_bins
        ie = np.round((el + math.pi / 2) / math.pi * (p.elevation_bins - 1)).astype(np.int64)
        ie = np.clip(ie, 0, p.elevation_bins - 1)
        return ia * p.elevation_bins + ie

    def _roll_index(self, rot: np.ndarray) -> np.ndarray:
        """The roll of the frame's y axis about its x axis, against a reference that depends
        only on the approach axis (world z projected, or world x when x is vertical)."""
        p = self.params
        x = rot[:, :, 0]
        y = rot[:, :, 1]
        ref = np.broadcast_to(np.array([0.0, 0.0, 1.0]), x.shape).copy()
        vertical = np.abs(x[:, 2]) > 0.9
        ref[vertical] = [1.0, 0.0, 0.0]
        r1 = ref - (ref * x).sum(1, keepdims=True) * x
        r1 /= np.linalg.norm(r1, axis=1, keepdims=True)
        r2 = np.cross(x, r1)
        ang = np.arctan2((y * r2).sum(1), (y * r1).sum(1))
        ir = np.floor((ang + math.pi) / (2 * math.pi) * p.roll_bins).astype(np.int64)
        return np.clip(ir, 0, p.roll_bins - 1)

    def cell_ids(self, pos: np.ndarray, rot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        flat, inside = self._position_index(pos)
        p = self.params
        d = self._direction_index(rot[:, :, 0])
        r = self._roll_index(rot)
        return (flat * (p.azimuth_bins * p.elevation_bins) + d) * p.roll_bins + r, inside

    # --- queries ---------------------------------------------------------------------------
    def lookup(
        self,
        pos: np.ndarray,
        approach: np.ndarray,
        rotation: np.ndarray | None = None,
        *,
        spread: int = 0,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Visit counts and best manipulability for grasping-frame poses in the base frame:
        ``pos`` (N x 3), ``approach`` (N x 3, the frame's x axis); with ``rotation``
        (N x 3 x 3) the roll bin too, else summed over every roll (the skills' IK leaves the
        roll free). ``spread`` = k takes the best cell within k voxels of each position (a
        sampled map is sparse; IK confirms the answer)."""
        if spread > 0:
            best_n = best_m = None
            r = range(-spread, spread + 1)
            for dx in r:
                for dy in r:
                    for dz in r:
                        off = np.array([dx, dy, dz], float) * self.params.voxel
                        n, m = self.lookup(np.atleast_2d(pos) + off, approach, rotation)
                        best_n = n if best_n is None else np.maximum(best_n, n)
                        best_m = m if best_m is None else np.maximum(best_m, m)
            return best_n, best_m  # type: ignore[return-value]
        pos = np.atleast_2d(np.asarray(pos, float))
        approach = np.atleast_2d(np.asarray(approach, float))
        if pos.shape[1] != 3 or approach.shape != pos.shape:
            raise ConfigError(
                f"reachability lookup: positions and approaches must both be N x 3, got "
                f"{pos.shape} and {approach.shape}"
            )
        p = self.params
        flat, inside = self._position_index(pos)
        d = self._direction_index(approach)
        base = (flat * (p.azimuth_bins * p.elevation_bins) + d) * p.roll_bins
        if rotation is not None:
            ids = base + self._roll_index(np.asarray(rotation, float))
            if not len(self.cells):
                return np.zeros(len(ids), np.int64), np.zeros(len(ids), np.float32)
            i = np.clip(np.searchsorted(self.cells, ids), 0, len(self.cells) - 1)
            hit = (self.cells[i] == ids) & inside
            return np.where(hit, self.counts[i], 0), np.where(hit, self.manip[i], 0.0)
        a = np.searchsorted(self.cells, base, side="left")
        b = np.searchsorted(self.cells, base + p.roll_bins, side="left")
        counts = np.where(inside, self._cum[b] - self._cum[a], 0)
        manip = np.zeros(len(base), np.float32)
        some = np.flatnonzero(counts > 0)
        if len(some):  # best manipulability over the run of roll cells (at most roll_bins)
            for off in range(p.roll_bins):
                j = a[some] + off
                ok = j < b[some]
                jj = np.where(ok, j, 0)
                manip[some] = np.maximum(manip[some], np.where(ok, self.manip[jj], 0.0))
        return counts, manip

    # --- storage ---------------------------------------------------------------------------
    def save(self, path: Path) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(path.name + f".{os.getpid()}.tmp.npz")
        np.savez_compressed(
            tmp,
            cells=self.cells,
            counts=self.counts.astype(np.uint32),
            manip=self.manip,
            meta=np.array(
                json.dumps(
                    {
                        "key": self.key,
                        "params": asdict(self.params),
                        "format": FORMAT,
                        "build_seconds": self.build_seconds,
                    }
                )
            ),
        )
        os.replace(tmp, path)

    @classmethod
    def load(cls, path: Path) -> ReachabilityMap:
        """Read a map file; raises :class:`ConfigError` saying what is wrong with it."""
        try:
            with np.load(path, allow_pickle=False) as z:
                meta = json.loads(str(z["meta"]))
                cells, counts, manip = z["cells"], z["counts"], z["manip"]
        except Exception as e:  # any unreadable file is reported the same way
            raise ConfigError(
                f"reachability map {path}: unreadable ({type(e).__name__}: {e})"
            ) from None
        if not (len(cells) == len(counts) == len(manip)) or np.any(np.diff(cells) <= 0):
            raise ConfigError(f"reachability map {path}: arrays of different lengths or unsorted")
        raw = meta.get("params", {})
        raw["extent"] = tuple(tuple(e) for e in raw.get("extent", ()))
        params = ReachParams(**raw)
        return cls(
            params, cells, counts, manip, meta.get("key", ""), meta.get("build_seconds", 0.0)
        )


def build_map(
    chain: Chain,
    params: ReachParams,
    *,
    key: str = "",
    chunk: int = 250_000,
    progress: Callable[[int, int], None] | None = None,
) -> ReachabilityMap:
    """Sample ``params.samples`` configurations and bin their poses (see the module docstring)."""
    t0 = time.perf_counter()
    rng = np.random.default_rng(params.seed)
    empty = ReachabilityMap(params, np.zeros(0, np.int64), np.zeros(0), np.zeros(0))
    parts_c, parts_m = [], []
    done = 0
    while done < params.samples:
        n = min(chunk, params.samples - done)
        q = rng.uniform(chain.lower, chain.upper, size=(n, len(chain.lower)))
        pos, rot, man = chain.fk(q, jacobian=True)
        ids, inside = empty.cell_ids(pos, rot)
        ids, man = ids[inside], man[inside]
        order = np.lexsort((-man, ids))  # per cell, the best manipulability first
        ids, man = ids[order], man[order]
        first = np.concatenate([[True], ids[1:] != ids[:-1]])
        counts = np.diff(np.concatenate([np.flatnonzero(first), [len(ids)]]))
        parts_c.append(np.stack([ids[first], counts]))
        parts_m.append(man[first])
        done += n
        if progress is not None:
            progress(done, params.samples)
    allc = np.concatenate(parts_c, axis=1)
    allm = np.concatenate(parts_m)
    uniq, inv = np.unique(allc[0], return_inverse=True)
    counts = np.bincount(inv, weights=allc[1], minlength=len(uniq)).astype(np.int64)
    manip = np.zeros(len(uniq), np.float32)
    np.maximum.at(manip, inv, allm.astype(np.float32))
    return ReachabilityMap(params, uniq, counts, manip, key, time.perf_counter() - t0)


def cache_dir() -> Path:
    """Where maps are cached: ``IALP_CACHE_DIR``, else ``$XDG_CACHE_HOME/ialp``, else
    ``~/.cache/ialp``."""
    if os.environ.get("IALP_CACHE_DIR"):
        return Path(os.environ["IALP_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "ialp"


def map_key(model_text: bytes, name: str, params: ReachParams) -> str:
    """The cache key: the robot model's bytes, the map's name, the parameters, the format."""
    h = hashlib.sha256(model_text)
    h.update(json.dumps({"name": name, "params": asdict(params), "format": FORMAT}).encode())
    return h.hexdigest()[:24]


def load_or_build(
    model: Any,
    frame_id: int,
    model_text: bytes,
    name: str,
    params: ReachParams | None = None,
    *,
    directory: Path | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> ReachabilityMap:
    """The map of the chain from ``model``'s root to ``frame_id`` (a reduced Pinocchio model
    of one arm), named ``name`` (robot and arm), from the cache, built (and cached) when the
    file is missing, unreadable or stale (built from another model text or other parameters:
    logged). ``model_text`` (the URDF's bytes) keys the cache."""
    params = params or ReachParams()
    key = map_key(model_text, name, params)
    path = (directory or cache_dir()) / f"reach-{name}-{params.samples}.npz"
    if path.exists():
        try:
            m = ReachabilityMap.load(path)
            if m.key == key:
                return m
            log.warning(
                "reachability map %s is stale (built for key %s, now %s): rebuilding",
                path,
                m.key or "?",
                key,
            )
        except ConfigError as e:
            log.warning("%s: rebuilding", e)
    else:
        log.info("building the reachability map %s (%d samples)", name, params.samples)
    m = build_map(Chain(model, frame_id), params, key=key, progress=progress)
    try:
        m.save(path)
    except OSError as e:  # a read-only cache: keep the map in memory
        log.warning("reachability map not cached at %s: %s", path, e)
    return m


@dataclass(frozen=True)
class BasePose:
    x: float
    y: float
    yaw: float
    count: int
    manipulability: float


def base_poses(
    maps: Sequence[ReachabilityMap],
    target: np.ndarray,
    approaches: np.ndarray,
    *,
    free: Callable[[np.ndarray], np.ndarray] | None = None,
    near: Sequence[float] | None = None,
    radii: Sequence[float] = tuple(np.arange(0.35, 1.01, 0.05)),
    yaws: int = 36,
    threshold: int = 1,
    spread: int = 0,
    also: Sequence[tuple[ReachabilityMap, np.ndarray, np.ndarray]] = (),
) -> list[BasePose]:
    """The inverted map: base poses (x, y, yaw on the floor) from which the grasping frame
    reaches ``target`` (world) along one of ``approaches`` (K x 3, world) in some arm's map
    with at least ``threshold`` samples. ``free(xy)`` (N x 2 -> N bool) keeps the poses where
    the base fits; ``also`` lists more (map, point, approach) that must be reached from the
    same pose (the other hand of a two-handed grasp); ``near`` (x, y) orders them by distance
    from there, ties by manipulability;
    without it, best manipulability first (with it: by 10 cm rings of distance, then
    manipulability)."""
    target = np.asarray(target, float)
    approaches = np.atleast_2d(np.asarray(approaches, float))
    ang = np.arange(16) * (2 * math.pi / 16)
    rr, aa, yy = np.meshgrid(
        np.asarray(radii, float), ang, np.arange(yaws) * (2 * math.pi / yaws), indexing="ij"
    )
    rr, aa, yy = rr.ravel(), aa.ravel(), yy.ravel()
    bx = target[0] + rr * np.cos(aa)
    by = target[1] + rr * np.sin(aa)
    ok = np.ones(len(bx), bool) if free is None else np.asarray(free(np.stack([bx, by], 1)), bool)
    bx, by, yy = bx[ok], by[ok], yy[ok]
    if not len(bx):
        return []
    c, s = np.cos(yy), np.sin(yy)
    dx, dy = target[0] - bx, target[1] - by
    local = np.stack([c * dx + s * dy, -s * dx + c * dy, np.full(len(bx), target[2])], 1)
    best_n = np.zeros(len(bx), np.int64)
    best_m = np.zeros(len(bx), np.float32)
    for a in approaches:
        la = np.stack([c * a[0] + s * a[1], -s * a[0] + c * a[1], np.full(len(bx), a[2])], 1)
        for m in maps:
            n, man = m.lookup(local, la, spread=spread)
            better = man > best_m
            best_m = np.where(better & (n >= threshold), man, best_m)
            best_n = np.maximum(best_n, n)
    for m, p, a in also:  # more hands that must reach from the same base pose
        p, a = np.asarray(p, float), np.asarray(a, float)
        dx, dy = p[0] - bx, p[1] - by
        lp = np.stack([c * dx + s * dy, -s * dx + c * dy, np.full(len(bx), p[2])], 1)
        la = np.stack([c * a[0] + s * a[1], -s * a[0] + c * a[1], np.full(len(bx), a[2])], 1)
        n, man = m.lookup(lp, la, spread=spread)
        best_n = np.where(n >= threshold, best_n, 0)
        best_m = np.minimum(best_m, man)
    keep = np.flatnonzero((best_n >= threshold) & (best_m > 0))
    if near is not None:  # the nearest 10 cm ring first, the best manipulability within it
        d = np.hypot(bx[keep] - near[0], by[keep] - near[1])
        order = np.lexsort((-best_m[keep], np.floor(d / 0.1)))
    else:
        order = np.argsort(-best_m[keep], kind="stable")
    return [
        BasePose(float(bx[i]), float(by[i]), float(yy[i]), int(best_n[i]), float(best_m[i]))
        for i in keep[order]
    ]
