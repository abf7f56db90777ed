"""What a simulated episode leaves on disk: the head camera's images and a top-down map.

:func:`save_frames` writes, for every frame the world captured (each observation and each
scan), the RGB image, the depth as a colour-mapped image and the instance segmentation;
:func:`top_down_map` draws the room's occupancy grid, the objects where they are at the end
and the base's path, start and end.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ialp.sim.world import SimWorld

__all__ = ["save_frames", "top_down_map"]


def save_frames(world: SimWorld, folder: str | Path) -> list[Path]:
    """Write the captured frames as PNG files into ``folder``; returns the files."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.image as mpimg
    import matplotlib.pyplot as plt

    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    for i, (step, what, frame) in enumerate(world.frames_log):
        stem = f"{i:03d}-step{step:02d}-{what.replace(' ', '_')}"
        if frame.rgb is not None:
            p = out / f"{stem}-rgb.png"
            mpimg.imsave(p, frame.rgb)
            written.append(p)
        if frame.depth is not None:
            p = out / f"{stem}-depth.png"
            d = np.clip(frame.depth, 0.0, 8.0)
            mpimg.imsave(p, d, cmap="viridis", vmin=0.0, vmax=max(float(d.max()), 0.5))
            written.append(p)
        if frame.segmentation is not None:
            p = out / f"{stem}-seg.png"
            mpimg.imsave(p, frame.segmentation, cmap="tab20", vmin=0, vmax=20)
            written.append(p)
    plt.close("all")
    return written


def top_down_map(world: SimWorld, path: str | Path, *, title: str = "") -> Path:
    """The room from above with the robot's path; written to ``path`` (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    grid = world._grid
    ext = grid.extent
    fig, ax = plt.subplots(figsize=(8, 6.4), dpi=110)
    shade = np.where(grid.occupied, 0.35, np.where(grid.free, 1.0, 0.85))
    ax.imshow(shade.T, origin="lower", extent=ext, cmap="gray", vmin=0, vmax=1)
    scene = world._built.scene
    for o in scene.objects:
        if o.shape == "wall" or o.name == "floor":
            continue
        lo, hi = world.object_aabb(o.name)
        colour = o.color[:3]
        ax.add_patch(
            Rectangle(
                (lo[0], lo[1]), hi[0] - lo[0], hi[1] - lo[1], fc=colour, ec="k", lw=0.6, alpha=0.8
            )
        )
        if o.type:
            ax.annotate(o.name, ((lo[0] + hi[0]) / 2, hi[1] + 0.04), ha="center", fontsize=7)
    pts = np.asarray(world.path_log)
    if len(pts):
        ax.plot(pts[:, 0], pts[:, 1], "-", color="tab:red", lw=1.6, label="base path")
        ax.plot(*pts[0], "o", color="tab:green", ms=8, label="start")
        ax.plot(*pts[-1], "s", color="tab:red", ms=8, label="end")
    base = world._true_base()
    ax.arrow(
        base[0],
        base[1],
        0.35 * np.cos(base[2]),
        0.35 * np.sin(base[2]),
        width=0.03,
        color="tab:red",
    )
    ax.set_xlim(ext[0], ext[1])
    ax.set_ylim(ext[2], ext[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title or f"scene {scene.name}: the robot's path")
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out)
    plt.close(fig)
    return out
