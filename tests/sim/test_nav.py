"""The base's grid: obstacles inflated by the base's radius, shortest paths, straight lines
where the free space allows."""

from __future__ import annotations

import itertools
import math

import numpy as np

from ialp.sim.nav import NavGrid


def _grid():
    g = NavGrid((-2.0, 2.0, -2.0, 2.0), 0.05)
    g.add_box(np.array([0.0, 0.0, 0.5]), np.array([0.2, 1.0, 0.5]), np.eye(3))  # a wall
    g.inflate(0.3)
    return g


def test_obstacles_are_inflated():
    g = _grid()
    assert not g.is_free((0.0, 0.0))
    assert not g.is_free((0.4, 0.0))  # within 0.3 m of the face at 0.2
    assert g.is_free((0.6, 0.0))
    assert not g.is_free((5.0, 0.0))  # outside the map


def test_a_path_goes_round_the_wall_and_is_straight_where_it_can_be():
    g = _grid()
    p = g.path((-1.0, 0.0), (1.0, 0.0))
    assert p is not None
    pts = np.asarray(p.points)
    assert pts[0].tolist() == [-1.0, 0.0] and pts[-1].tolist() == [1.0, 0.0]
    assert all(g.is_free(tuple(q)) for q in pts)
    assert all(g.segment_free(tuple(a), tuple(b)) for a, b in itertools.pairwise(pts))
    assert len(pts) <= 8  # a few corners, not a staircase of cells
    # round the end of the wall (it reaches y = ±1.0, inflated to ±1.3)
    assert np.abs(pts[:, 1]).max() >= 1.2
    assert 2.6 < p.length < 2 * math.hypot(1.0, 1.35) + 0.3
    assert math.isclose(g.distance((-1.0, 0.0), (1.0, 0.0)), p.length, rel_tol=0.15)


def test_no_path_into_an_obstacle_or_an_enclosed_cell():
    g = NavGrid((-2.0, 2.0, -2.0, 2.0), 0.05)
    for c, h in (
        ((0, 1.0), (1.0, 0.05)),
        ((0, -1.0), (1.0, 0.05)),
        ((1.0, 0), (0.05, 1.0)),
        ((-1.0, 0), (0.05, 1.0)),
    ):
        g.add_box(np.array([*c, 0.5]), np.array([*h, 0.5]), np.eye(3))
    g.inflate(0.2)
    assert g.path((-1.6, -1.6), (0.0, 0.0)) is None
    assert math.isinf(g.distance((-1.6, -1.6), (0.0, 0.0)))
    assert g.path((-1.6, -1.6), (1.0, 0.0)) is None
