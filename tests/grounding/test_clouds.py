"""The fine cloud store: labelled points from frames, carving what a later frame sees through,
forgetting a picked object, the memory bound, and bad frames."""

from __future__ import annotations

import numpy as np

from ialp.grounding.clouds import CloudStore
from ialp.grounding.recognition import Detection
from ialp.observation import CameraFrame

W, H, F = 80, 60, 60.0


def down_frame(
    box_top: float | None, height: float = 2.0, nan: bool = False
) -> tuple[CameraFrame, list[Detection]]:
    """A camera ``height`` m up looking straight down; a box whose top is ``box_top`` m high
    fills the image's middle (label 'box'); the floor elsewhere."""
    depth = np.full((H, W), height, np.float32)
    mask = np.zeros((H, W), bool)
    mask[20:40, 30:50] = True
    if box_top is not None:
        depth[mask] = height - box_top
    pose = (0.0, 0.0, height, 0.0, 1.0, 0.0, 0.0) if not nan else (np.nan,) * 7
    frame = CameraFrame(name="head", depth=depth, intrinsics=(F, F, W / 2, H / 2), pose=pose)
    dets = [Detection("box", "box", mask)] if box_top is not None else []
    return frame, dets


def test_points_are_labelled_by_their_mask_and_a_picked_object_is_forgotten():
    store = CloudStore(size=0.01, band=(0.05, 2.0))
    f, d = down_frame(0.5)
    assert store.integrate(f, d) > 0
    box = store.instance("box")
    assert len(box) > 50 and np.allclose(box[:, 2], 0.5, atol=0.011)
    assert len(store.instance("nothing")) == 0
    assert "box" in store.touched
    store.forget("box")
    assert len(store.instance("box")) == 0


def test_a_later_frame_that_sees_through_old_points_carves_them():
    store = CloudStore(size=0.01, band=(0.05, 2.0))
    store.integrate(*down_frame(0.5))
    assert len(store.instance("box")) > 50
    f, _ = down_frame(None)  # the box is gone: the camera now sees the floor there
    store.integrate(f, [])
    assert len(store.instance("box")) == 0


def test_what_the_hand_holds_is_not_stored():
    store = CloudStore(size=0.01, band=(0.05, 2.0))
    f, d = down_frame(0.5)
    store.integrate(f, d, skip=("box",))
    assert len(store.instance("box")) == 0


def test_memory_is_bounded_and_bad_frames_add_nothing():
    store = CloudStore(size=0.01, band=(-1.0, 2.0), max_points=1000)
    f, d = down_frame(0.5)
    store.integrate(f, d)
    assert len(store) <= 1000
    empty = CameraFrame(
        name="head",
        depth=np.zeros((H, W), np.float32),
        intrinsics=(F, F, W / 2, H / 2),
        pose=f.pose,
    )
    assert CloudStore().integrate(empty) == 0
    assert CloudStore().integrate(*down_frame(0.5, nan=True)) == 0
    assert CloudStore().integrate(CameraFrame(name="rgb only")) == 0
