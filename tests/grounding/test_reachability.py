"""The reachability map: batched kinematics against Pinocchio, binning and lookup, the cache
(built, reused, rebuilt when corrupt or stale), and base poses from the inverted map."""

from __future__ import annotations

import logging

import numpy as np
import pytest

from ialp.errors import ConfigError
from ialp.grounding.reachability import (
    Chain,
    ReachabilityMap,
    ReachParams,
    base_poses,
    build_map,
    cache_dir,
)
from ialp.sim.robot import Kinematics, reachability_map

SMALL = ReachParams(samples=20_000)


@pytest.fixture(scope="module")
def kin():
    return Kinematics("tiago_dual", "right")


@pytest.fixture(scope="module")
def small_map(kin):
    return build_map(Chain(kin.model, kin.frame), SMALL)


def test_batched_kinematics_match_pinocchio(kin):
    import pinocchio as pin

    chain = Chain(kin.model, kin.frame)
    rng = np.random.default_rng(3)
    q = rng.uniform(kin.lower, kin.upper, (10, len(kin.lower)))
    pos, rot, man = chain.fk(q, jacobian=True)
    for i in range(len(q)):
        p, r = kin.fk(q[i])
        assert np.allclose(p, pos[i], atol=1e-9) and np.allclose(r, rot[i], atol=1e-9)
        J = pin.computeFrameJacobian(kin.model, kin.data, q[i], kin.frame, pin.LOCAL_WORLD_ALIGNED)
        assert man[i] == pytest.approx(np.sqrt(np.linalg.det(J @ J.T)), rel=1e-6, abs=1e-9)


def test_sampled_poses_are_found_and_far_ones_are_not(kin, small_map):
    chain = Chain(kin.model, kin.frame)
    rng = np.random.default_rng(SMALL.seed)  # the very samples the map was built from
    q = rng.uniform(chain.lower, chain.upper, (500, len(chain.lower)))
    pos, rot = chain.fk(q)
    n, m = small_map.lookup(pos, rot[:, :, 0])
    inside = np.all((pos > [-0.8, -1.4, 0.0]) & (pos < [1.4, 1.4, 2.0]), axis=1)
    assert (n[inside] >= 1).all() and (m[inside] > 0).all()
    n6, _ = small_map.lookup(pos, rot[:, :, 0], rot)
    assert (n6[inside] >= 1).all() and (n6 <= n).all()
    far, _ = small_map.lookup(np.array([[5.0, 0.0, 1.0], [0.5, 0.0, 2.5]]), np.eye(3)[:2])
    assert (far == 0).all()
    assert small_map.counts.sum() <= SMALL.samples


def test_lookup_checks_its_input(small_map):
    with pytest.raises(ConfigError, match="N x 3"):
        small_map.lookup(np.zeros((4, 2)), np.zeros((4, 2)))
    with pytest.raises(ConfigError, match="samples"):
        ReachParams(samples=10)
    with pytest.raises(ConfigError, match="voxel"):
        ReachParams(voxel=2.0)


def test_the_cache_is_reused_and_rebuilt_when_corrupt_or_stale(tmp_path, caplog):
    m1 = reachability_map("tiago_dual", "right", SMALL, directory=tmp_path)
    files = list(tmp_path.glob("reach-tiago_dual-right-*.npz"))
    assert len(files) == 1
    m2 = reachability_map("tiago_dual", "right", SMALL, directory=tmp_path)
    assert m2.key == m1.key and m2.build_seconds == pytest.approx(m1.build_seconds)
    assert np.array_equal(m1.cells, m2.cells)
    files[0].write_bytes(b"not a map")
    with caplog.at_level(logging.WARNING, logger="ialp.grounding.reachability"):
        m3 = reachability_map("tiago_dual", "right", SMALL, directory=tmp_path)
    assert "unreadable" in caplog.text and np.array_equal(m3.cells, m1.cells)
    caplog.clear()
    stale = ReachabilityMap(SMALL, m1.cells, m1.counts, m1.manip, key="an-older-model")
    stale.save(files[0])
    with caplog.at_level(logging.WARNING, logger="ialp.grounding.reachability"):
        m4 = reachability_map("tiago_dual", "right", SMALL, directory=tmp_path)
    assert "stale" in caplog.text and m4.key == m1.key
    assert ReachabilityMap.load(files[0]).key == m1.key  # the rebuilt map replaced it


def test_the_cache_folder_follows_the_environment(monkeypatch, tmp_path):
    monkeypatch.setenv("IALP_CACHE_DIR", str(tmp_path / "c"))
    assert cache_dir() == tmp_path / "c"
    monkeypatch.delenv("IALP_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "x"))
    assert cache_dir() == tmp_path / "x" / "ialp"


def test_base_poses_reach_the_target_and_an_unreachable_target_has_none(kin, small_map):
    target = np.array([2.0, 1.0, 0.8])
    approach = np.array([[1.0, 0.0, 0.0]])
    poses = base_poses([small_map], target, approach, near=(0.0, 0.0))
    assert poses
    best = poses[0]
    d = np.hypot(target[0] - best.x, target[1] - best.y)
    assert 0.3 <= d <= 1.05 and best.count >= 1
    # the map's answer is confirmed by IK from the proposed pose for most of the first few
    ok = 0
    for p in poses[:5]:
        c, s = np.cos(p.yaw), np.sin(p.yaw)
        local = np.array(
            [
                c * (target[0] - p.x) + s * (target[1] - p.y),
                -s * (target[0] - p.x) + c * (target[1] - p.y),
                target[2],
            ]
        )
        a = np.array(
            [c * approach[0, 0] + s * approach[0, 1], -s * approach[0, 0] + c * approach[0, 1], 0]
        )
        ok += kin.ik(local, a).ok
    assert ok >= 3
    assert base_poses([small_map], np.array([2.0, 1.0, 3.5]), approach) == []
    blocked = base_poses([small_map], target, approach, free=lambda xy: np.zeros(len(xy), bool))
    assert blocked == []
