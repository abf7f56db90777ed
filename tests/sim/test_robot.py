"""TIAGo++ from example-robot-data: the conversion for MuJoCo, and Pinocchio kinematics that
agree with MuJoCo's."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest

import ialp.sim  # noqa: F401  (offscreen GL)
from ialp.errors import UnknownNameError
from ialp.sim.robot import Kinematics, description_dir, mujoco_urdf


def test_the_urdf_is_converted_at_load_time():
    xml = mujoco_urdf("tiago_dual")
    root = ET.fromstring(xml)
    assert "package://" not in xml
    assert str(description_dir()) in xml
    meshes = [m.get("filename", "") for m in root.iter("mesh")]
    assert meshes and not any(m.lower().endswith(".dae") for m in meshes)
    compiler = root.find("mujoco/compiler")
    assert compiler is not None and compiler.get("discardvisual") == "false"
    assert root.find("gazebo") is None and root.find("transmission") is None
    for inertia in root.iter("inertia"):
        g = {k: float(inertia.get(k, 0)) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
        t = np.array(
            [
                [g["ixx"], g["ixy"], g["ixz"]],
                [g["ixy"], g["iyy"], g["iyz"]],
                [g["ixz"], g["iyz"], g["izz"]],
            ]
        )
        assert np.linalg.eigvalsh(t).min() > 0


def test_unknown_robot_and_arm_are_named():
    with pytest.raises(UnknownNameError, match="did you mean 'tiago'"):
        mujoco_urdf("tiagoo")
    with pytest.raises(UnknownNameError, match="arm of tiago"):
        Kinematics("tiago", arm="left")


def test_ik_reaches_a_pose_in_front_and_refuses_one_out_of_reach():
    k = Kinematics("tiago_dual", "right")
    r = k.ik(np.array([0.6, -0.15, 0.8]), np.array([1.0, 0.0, 0.0]))
    assert r.ok and r.error < 0.01
    p, rot = k.fk(r.q)
    assert np.allclose(p, [0.6, -0.15, 0.8], atol=0.011)
    assert rot[:, 0] @ np.array([1.0, 0.0, 0.0]) > 0.99
    assert np.all(r.q >= k.lower - 1e-9) and np.all(r.q <= k.upper + 1e-9)
    far = k.ik(np.array([1.6, 0.0, 0.8]), None, restarts=1)
    assert not far.ok and far.error > 0.3


def test_pinocchio_and_mujoco_agree_on_the_hand():
    import mujoco

    from ialp.sim.build import build_scene
    from ialp.sim.scene import load_scene

    built = build_scene(load_scene("room"))
    k = Kinematics("tiago_dual", "right")
    q = np.array([0.2, 0.3, -0.5, 0.4, 1.2, -0.3, 0.5, 0.2])
    d = built.data
    for name, v in zip(k.joints, q, strict=True):
        d.qpos[built.robot_qpos[name]] = v
    sx, sy, syaw = built.scene.start
    mujoco.mj_forward(built.model, d)
    bid = mujoco.mj_name2id(
        built.model, mujoco.mjtObj.mjOBJ_BODY, "robot/hand_right_grasping_frame"
    )
    c, s = np.cos(syaw), np.sin(syaw)
    base = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    p_pin, r_pin = k.fk(q)
    assert np.allclose(d.xpos[bid], base @ p_pin + [sx, sy, 0], atol=1e-6)
    assert np.allclose(d.xmat[bid].reshape(3, 3), base @ r_pin, atol=1e-6)
