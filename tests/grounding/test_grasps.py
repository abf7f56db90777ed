"""Grasp sampling on synthetic clouds: antipodal pairs that fit the hand, collisions with the
scene, and bad input (an empty cloud, three points, an object wider than the hand)."""

from __future__ import annotations

import numpy as np
import pytest

from ialp.errors import ConfigError
from ialp.grounding.grasps import HandGeometry, sample_grasps


def box_cloud(size=(0.07, 0.07, 0.12), at=(1.0, 0.0, 0.75), step=0.005):
    """The faces a camera at the robot (-x of the box) and above sees: top and front."""
    sx, sy, sz = size
    x0, y0, z0 = at
    u, v = np.mgrid[0:sx:step, 0:sy:step]
    top = np.stack([u.ravel(), v.ravel() - sy / 2, np.full(u.size, sz)], 1)
    u, v = np.mgrid[0:sy:step, 0:sz:step]
    front = np.stack([np.zeros(u.size), u.ravel() - sy / 2, v.ravel()], 1)
    return np.concatenate([top, front]) + np.array([x0, y0, z0])


def table(z=0.75, x=(0.6, 1.4), y=(-0.4, 0.4), step=0.01):
    u, v = np.mgrid[x[0] : x[1] : step, y[0] : y[1] : step]
    return np.stack([u.ravel(), v.ravel(), np.full(u.size, z)], 1)


def test_a_small_box_has_grasps_that_fit_the_hand():
    hand = HandGeometry()
    r = sample_grasps(box_cloud(), table(), hand, robot_xy=(0.3, 0.0))
    assert r.grasps and r.pairs >= len(r.grasps)
    for g in r.grasps:
        assert hand.min_width <= g.width <= hand.max_width
        assert 0.0 <= g.margin <= 1.0
        # the grasping point lies inside the box (a grasp is never at a distance)
        assert 0.99 <= g.position[0] <= 1.08 and abs(g.position[1]) <= 0.04
        assert 0.75 < g.position[2] <= 0.87
    kinds = {g.kind for g in r.grasps}
    assert kinds <= {"top", "side"} and kinds
    assert [g.score for g in r.grasps] == sorted((g.score for g in r.grasps), reverse=True)


def test_an_object_wider_than_the_hand_has_no_grasp():
    r = sample_grasps(box_cloud((0.25, 0.25, 0.12)), table(), robot_xy=(0.3, 0.0))
    assert not r.grasps and "hand" in r.reason


def test_neighbours_on_both_sides_block_the_side_grasps():
    obj = box_cloud()
    walls = [box_cloud((0.07, 0.07, 0.3), at=(1.0, dy, 0.75)) for dy in (-0.085, 0.085)]
    behind = box_cloud((0.07, 0.3, 0.3), at=(1.085, 0.0, 0.75))
    lid = table(z=0.9, x=(0.95, 1.12), y=(-0.1, 0.1), step=0.005)  # a shelf board just above
    scene = np.concatenate([table(), *walls, behind, lid])
    free = sample_grasps(obj, table(), robot_xy=(0.3, 0.0))
    boxed = sample_grasps(obj, scene, robot_xy=(0.3, 0.0))
    assert free.grasps
    assert len(boxed.grasps) < len(free.grasps) or not boxed.grasps
    assert boxed.rejected["collision"] > free.rejected["collision"]
    for g in boxed.grasps:  # whatever survives closes along x, between the free faces
        assert abs(g.closing[1]) < 0.5


@pytest.mark.parametrize("n", [0, 3])
def test_too_few_points_give_a_reason_not_an_error(n):
    r = sample_grasps(box_cloud()[:n], table())
    assert not r.grasps and "object points" in r.reason and r.best is None


def test_nan_points_are_left_out():
    pts = box_cloud()
    pts[::7] = np.nan
    assert sample_grasps(pts, table(), robot_xy=(0.3, 0.0)).grasps


def test_the_hand_is_measured_from_the_robot_model():
    from ialp.sim.robot import hand_geometry

    hand = hand_geometry("tiago_dual", "right")
    assert 0.08 <= hand.max_width <= 0.15  # the hey5 hand wraps objects up to about 11 cm
    assert hand.source.startswith("tiago_dual")
    assert hand.span > 0.03 and hand.finger_reach > 0
    left = hand_geometry("tiago_dual", "left")
    assert left.max_width == pytest.approx(hand.max_width, abs=1e-3)


def test_bad_hand_parameters_say_what_is_accepted():
    with pytest.raises(ConfigError, match="min_width"):
        HandGeometry(max_width=0.01, min_width=0.02)
    with pytest.raises(ConfigError, match="mu"):
        HandGeometry(mu=0.0)
