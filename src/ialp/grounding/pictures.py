"""Pictures a person can check: the occupancy grid with an A* path and its goal pose, the
last look's frame with the matched mask, and the voxel map coloured by instance; for
manipulation, the frame with the object's mask and its surviving grasps, a slice of the
reachability map around the robot with the proposed base pose, and a receptacle's fitted
surface with the release point."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["write_manipulation_pictures", "write_pictures"]


def write_pictures(world: Any, folder: Path, target: str | None = None) -> list[Path]:
    """Write the three pictures for ``world.mapper`` (a map-perception world) into
    ``folder``; ``target`` is the object the path goes to (default: the last look's)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    mp = world.mapper
    folder.mkdir(parents=True, exist_ok=True)
    pose = world._robot.base
    out: list[Path] = []
    names = [o.name for o in world._require().objects]
    if target is None:
        seen = [d.key for d in mp.view]
        target = next((n for n in names if n in seen), names[0])

    # 1. occupancy + A* path + goal pose
    g = mp._grid()
    fig, ax = plt.subplots(figsize=(8, 6.2), dpi=100)
    shade = np.where(g.occupied, 0.0, np.where(g.blocked, 0.55, 1.0))
    ax.imshow(shade.T, origin="lower", extent=g.extent, cmap="gray", vmin=0, vmax=1)
    plan = world.map_plan(target, world.standoff_for(target))
    ax.plot(pose[0], pose[1], "o", color="tab:green", ms=8, label="robot (believed)")
    if plan is not None:
        pts = np.asarray(plan.points)
        ax.plot(pts[:, 0], pts[:, 1], "-", color="tab:red", lw=2, label=f"A* to {target}")
        gx, gy, gyaw = plan.goal.x, plan.goal.y, plan.goal.yaw
        ax.arrow(gx, gy, 0.35 * math.cos(gyaw), 0.35 * math.sin(gyaw), width=0.03, color="tab:red")
    m = mp.match(target)
    if m is not None:
        p = m.instance.points(mp.map.size)
        ax.scatter(p[:, 0], p[:, 1], s=2, color="tab:orange", label=f"{target} (mapped)")
    ax.set_title("occupancy (black: occupied, grey: blocked or unseen) and the A* path")
    ax.legend(loc="lower right", fontsize=8)
    ax.set_aspect("equal")
    fig.tight_layout()
    out.append(folder / "occupancy-astar.png")
    fig.savefig(out[-1])
    plt.close(fig)

    # 2. the last look's frame with the matched mask
    frame = mp.view_frame
    if frame is not None and frame.rgb is not None:
        fig, ax = plt.subplots(figsize=(6.4, 4.8), dpi=100)
        ax.imshow(frame.rgb)
        text = mp.describe(target)
        best = max(mp.view, key=lambda d: mp._score(text, d), default=None)
        if best is not None:
            overlay = np.zeros((*best.mask.shape, 4))
            overlay[best.mask] = (1.0, 0.1, 0.1, 0.45)
            ax.imshow(overlay)
            ax.set_title(
                f"look: mask matched to {text!r} ({best.description!r}, "
                f"score {mp._score(text, best):.2f}, {best.pixels} px)"
            )
        ax.axis("off")
        fig.tight_layout()
        out.append(folder / "frame-mask.png")
        fig.savefig(out[-1])
        plt.close(fig)

    # 3. the voxel map coloured by instance (top view)
    owner = mp.map.instance_of_voxels()
    pts = mp.map.points()
    keys = mp.map.keys
    fig, ax = plt.subplots(figsize=(8, 6.2), dpi=100)
    ax.scatter(pts[:, 0], pts[:, 1], s=1, color="0.8")
    insts = sorted({*owner.values()} - {"floor"})
    cmap = plt.get_cmap("tab20")
    for k, name in enumerate(insts):
        sel = np.array([owner.get(int(key)) == name for key in keys])
        if sel.any():
            ax.scatter(pts[sel, 0], pts[sel, 1], s=2, color=cmap(k % 20), label=name)
    ax.set_aspect("equal")
    ax.set_title(f"voxel map ({len(mp.map)} voxels of {mp.map.size * 100:.0f} cm), by instance")
    ax.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=7, markerscale=4)
    fig.tight_layout()
    out.append(folder / "voxels-by-instance.png")
    fig.savefig(out[-1])
    plt.close(fig)
    return out


def _project(frame: Any, pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pixel coordinates (u, v) of world points in ``frame`` and whether each is in front."""
    fx, fy, cx, cy = frame.intrinsics
    w, x, y, z = frame.pose[3:7]
    rot = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    cam = (np.atleast_2d(pts) - np.asarray(frame.pose[:3])) @ rot
    front = cam[:, 2] > 0.05
    zc = np.where(front, cam[:, 2], 1.0)
    return np.stack([cam[:, 0] / zc * fx + cx, cam[:, 1] / zc * fy + cy], 1), front


def write_manipulation_pictures(world: Any, target: str, folder: Path) -> list[Path]:
    """Three pictures of ``world.manip`` for ``target``: the last look with the target's mask
    and surviving grasps (item) or handle; a slice of the reachability map (right arm) around
    the robot with the base poses the inverted map proposes; the fitted top surface of the
    target (a surface) or of the nearest surface, with the free cells and the release point."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    manip, mp = world.manip, world.mapper
    folder.mkdir(parents=True, exist_ok=True)
    pose = np.asarray(world._robot.base, float)
    out: list[Path] = []
    kind = manip.kind(target)

    # 1. the frame, the mask and the grasps
    frame, view = mp.view_frame, mp.view
    if frame is None and world.frames_log:  # no look since the last move: the last frame
        frame = world.frames_log[-1][2]
        view = mp.recognizer.detect(frame)
    if frame is not None and frame.rgb is not None:
        fig, ax = plt.subplots(figsize=(6.4, 4.8), dpi=100)
        ax.imshow(frame.rgb)
        det = next((d for d in view if d.key == (manip._key(target) or "")), None)
        if det is not None:
            overlay = np.zeros((*det.mask.shape, 4))
            overlay[det.mask] = (1.0, 0.1, 0.1, 0.45)
            ax.imshow(overlay)
        title = f"{target}: "
        if kind in ("item", "heavy"):
            res = manip.grasps(target, pose)
            for g in list(res.grasps)[::-1]:
                p = np.array(g.position)
                c = np.array(g.closing) * g.width / 2
                a = np.array(g.approach)
                uv, front = _project(frame, np.array([p - c, p + c, p - 0.08 * a]))
                if not front.all():
                    continue
                col = "yellow" if g is not res.grasps[0] else "lime"
                ax.plot(uv[:2, 0], uv[:2, 1], "-", color=col, lw=2)
                ax.annotate(
                    "",
                    xy=uv[0] / 2 + uv[1] / 2,
                    xytext=uv[2],
                    arrowprops={"arrowstyle": "->", "color": col},
                )
            title += f"{len(res.grasps)} grasps survive (best score "
            title += f"{res.grasps[0].score:.2f})" if res.grasps else f"-): {res.reason}"
        elif kind == "openable":
            h = manip.handle(target, pose)
            if h is not None:
                uv, front = _project(frame, h[0][None, :])
                if front.all():
                    ax.plot(uv[0, 0], uv[0, 1], "o", mfc="none", mec="lime", ms=14, mew=2)
            title += "handle " + ("found" if h is not None else "not found")
        else:
            title += "a receptacle (see the surface picture)"
        ax.set_title(title, fontsize=9)
        ax.axis("off")
        path = folder / "grasps.png"
        fig.savefig(path, bbox_inches="tight")
        plt.close(fig)
        out.append(path)

    # 2. a slice of the reachability map around the robot, at the target's height
    arm = manip.arms[0]
    rmap = manip.maps[arm]
    choices = manip.targets(target, pose)
    if choices:
        tgt = np.asarray(choices[0].positions[0])
        app = np.asarray(choices[0].approaches[0])
    else:
        pts, _s, _k = manip.cloud(target)
        tgt = pts.mean(0) if len(pts) else np.array([pose[0] + 0.6, pose[1], 0.8])
        app = np.array([tgt[0] - pose[0], tgt[1] - pose[1], 0.0])
        app /= np.linalg.norm(app) or 1.0
    xs = np.arange(-1.3, 1.31, rmap.params.voxel)
    gx, gy = np.meshgrid(xs, xs, indexing="ij")
    local = np.stack([gx.ravel(), gy.ravel(), np.full(gx.size, tgt[2])], 1)
    yaw = pose[2]
    c, s_ = math.cos(yaw), math.sin(yaw)
    # reachability index: the share of approach bins with samples in each cell
    p_ = rmap.params
    az = (np.arange(p_.azimuth_bins) / p_.azimuth_bins) * 2 * math.pi
    el = np.arange(p_.elevation_bins) / (p_.elevation_bins - 1) * math.pi - math.pi / 2
    reached = np.zeros(len(local))
    for e in el:
        for z in az:
            d = np.array([math.cos(e) * math.cos(z), math.cos(e) * math.sin(z), math.sin(e)])
            n, _m = rmap.lookup(local, np.tile(d, (len(local), 1)))
            reached += n > 0
    index = reached / (len(az) * len(el))
    la = np.tile([c * app[0] + s_ * app[1], -s_ * app[0] + c * app[1], app[2]], (len(local), 1))
    this, _m = rmap.lookup(local, la)
    world_xy = np.stack(
        [
            pose[0] + c * local[:, 0] - s_ * local[:, 1],
            pose[1] + s_ * local[:, 0] + c * local[:, 1],
        ],
        1,
    )
    fig, ax = plt.subplots(figsize=(7.0, 5.8), dpi=100)
    some = index > 0
    sc = ax.scatter(
        world_xy[some, 0],
        world_xy[some, 1],
        c=index[some],
        s=14,
        marker="s",
        cmap="viridis",
        vmin=0,
        vmax=max(0.05, float(index.max())),
    )
    fig.colorbar(sc, ax=ax, label="reachability index (share of approach bins reached)")
    hit = this > 0
    ax.scatter(
        world_xy[hit, 0],
        world_xy[hit, 1],
        s=30,
        marker="s",
        facecolors="none",
        edgecolors="magenta",
        linewidths=1.2,
        label="cells reached with the grasp's approach",
    )
    ax.plot(pose[0], pose[1], "o", color="tab:green", ms=9, label="robot (believed)")
    ax.arrow(pose[0], pose[1], 0.25 * c, 0.25 * s_, color="tab:green", width=0.01)
    ax.plot(tgt[0], tgt[1], "*", color="red", ms=14, label=f"{target} hand pose")
    proposed = manip.propose_base(target, pose)
    if proposed:
        b = proposed[0]
        ax.plot(
            b.x,
            b.y,
            "s",
            mfc="none",
            mec="orange",
            ms=12,
            mew=2,
            label=f"proposed base ({len(proposed)} candidates)",
        )
        ax.arrow(
            b.x, b.y, 0.25 * math.cos(b.yaw), 0.25 * math.sin(b.yaw), color="orange", width=0.01
        )
        others = np.array([[q.x, q.y] for q in proposed[1:200]])
        if len(others):
            ax.plot(others[:, 0], others[:, 1], ".", color="orange", ms=3, alpha=0.5)
    ax.set_aspect("equal")
    ax.set_title(
        f"{arm} arm's reachability at z = {tgt[2]:.2f} m, base frame of the robot "
        f"({rmap.counts.sum():,} samples)",
        fontsize=9,
    )
    ax.legend(fontsize=7, loc="upper right")
    path = folder / "reachability.png"
    fig.savefig(path, bbox_inches="tight")
    plt.close(fig)
    out.append(path)

    # 3. the fitted surface and the release point
    surf = target if kind == "surface" else None
    if surf is None:
        names = [o.name for o in world._require().objects if manip.kind(o.name) == "surface"]
        best = None
        for n in names:
            pts, _s, _k = manip.cloud(n)
            if len(pts):
                d = float(np.min(np.hypot(pts[:, 0] - pose[0], pts[:, 1] - pose[1])))
                if best is None or d < best[0]:
                    best = (d, n)
        surf = best[1] if best else None
    if surf is not None:
        manip.placeable(surf, pose)
        res = manip.release.get(surf)
        pts, scene, _k = manip.cloud(surf)
        fig, ax = plt.subplots(figsize=(6.4, 5.6), dpi=100)
        if len(scene):
            ax.scatter(scene[:, 0], scene[:, 1], s=1, c="lightgray", label="other points")
        if len(pts):
            sc = ax.scatter(pts[:, 0], pts[:, 1], s=2, c=pts[:, 2], cmap="viridis")
            fig.colorbar(sc, ax=ax, label=f"{surf} point height (m)")
        title = f"{surf}: "
        if res is not None and res.ok:
            for cand in res.extra.get("candidates", [])[1:]:
                ax.plot(cand[0], cand[1], "x", color="orange", ms=7)
            r = (manip.held_size or (0.05, 0.15))[0]
            ax.add_patch(plt.Circle(res.release[:2], r, fill=False, ec="red", lw=2))
            ax.plot(
                res.release[0],
                res.release[1],
                "+",
                color="red",
                ms=14,
                mew=2,
                label="release point",
            )
            s0 = res.chosen
            title += (
                f"plane at {s0.height:.3f} m, tilt {s0.tilt_deg:.1f}°, free "
                f"{s0.free_area:.2f} of {s0.area:.2f} m²"
            )
        else:
            title += "no free place" + (f": {res.reason}" if res is not None else "")
        ax.plot(pose[0], pose[1], "o", color="tab:green", ms=8, label="robot (believed)")
        if len(pts):
            lo, hi = pts.min(0), pts.max(0)
            ax.set_xlim(min(lo[0], pose[0]) - 0.2, max(hi[0], pose[0]) + 0.2)
            ax.set_ylim(min(lo[1], pose[1]) - 0.2, max(hi[1], pose[1]) + 0.2)
        ax.set_aspect("equal")
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=7, loc="upper right")
        path = folder / "surface.png"
        fig.savefig(path, bbox_inches="tight")
        plt.close(fig)
        out.append(path)
    return out
