"""Free top surfaces from synthetic clouds: a table with things on it, a shelf board with too
little room above, a covered table, and too few points."""

from __future__ import annotations

import numpy as np

from ialp.grounding.surfaces import free_surface


def plane(z, x=(0.0, 0.8), y=(0.0, 1.2), step=0.01):
    u, v = np.mgrid[x[0] : x[1] : step, y[0] : y[1] : step]
    return np.stack([u.ravel(), v.ravel(), np.full(u.size, z)], 1)


def block(lo, hi, step=0.01):
    g = np.mgrid[lo[0] : hi[0] : step, lo[1] : hi[1] : step, lo[2] : hi[2] : step]
    return g.reshape(3, -1).T


def test_a_table_top_is_found_and_the_release_point_avoids_what_stands_on_it():
    top = plane(0.75)
    legs = np.concatenate(
        [block((x, y, 0.0), (x + 0.04, y + 0.04, 0.74)) for x in (0, 0.76) for y in (0, 1.16)]
    )
    thing = block((0.3, 0.5, 0.75), (0.5, 0.7, 0.95))
    prefer = np.array([0.4, 0.6, 0.85])  # right on the thing
    r = free_surface(np.concatenate([top, legs]), thing, 0.05, 0.12, prefer=prefer)
    assert r.ok and abs(r.release[2] - 0.75) < 0.01
    x, y, _ = r.release
    # the footprint (5 cm + 2 cm margin) clears the thing's box
    dx = max(0.3 - x, x - 0.5, 0.0)
    dy = max(0.5 - y, y - 0.7, 0.0)
    assert np.hypot(dx, dy) >= 0.06
    assert r.chosen.area > 0.8 and 0.0 < r.chosen.free_area < r.chosen.area
    assert r.chosen.tilt_deg < 1.0
    assert len(r.extra["candidates"]) >= 2


def test_a_board_with_too_little_room_above_is_refused_and_the_one_below_is_used():
    low, high = plane(0.4, y=(0, 0.8)), plane(0.6, y=(0, 0.8))
    r = free_surface(np.concatenate([low, high]), None, 0.05, 0.25)  # 25 cm tall object
    assert r.ok and abs(r.release[2] - 0.6) < 0.01  # only the top board has room
    r2 = free_surface(np.concatenate([low, high]), None, 0.05, 0.12)
    assert {round(s.height, 2) for s in r2.surfaces} == {0.4, 0.6}


def test_a_covered_table_has_no_free_place():
    top = plane(0.75, x=(0, 0.4), y=(0, 0.4))
    cover = block((0.0, 0.0, 0.76), (0.4, 0.4, 0.8), step=0.02)
    r = free_surface(top, cover, 0.05, 0.1)
    assert not r.ok and "no free" in r.reason


def test_too_few_points_give_a_reason():
    r = free_surface(plane(0.75)[:3], None, 0.05, 0.1)
    assert not r.ok and "receptacle points" in r.reason
    r = free_surface(np.zeros((0, 3)), None, 0.05, 0.1)
    assert not r.ok


def test_a_tilted_plane_is_not_a_surface():
    p = plane(0.0, x=(0, 0.5), y=(0, 0.5))
    p[:, 2] = 0.6 + 0.5 * p[:, 0]  # 27° slope
    r = free_surface(p, None, 0.05, 0.1)
    assert not r.ok
