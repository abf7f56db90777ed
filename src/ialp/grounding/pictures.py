"""Pictures a person can check: the occupancy grid with an A* path and its goal pose, the
last look's frame with the matched mask, and the voxel map coloured by instance."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["write_pictures"]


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
