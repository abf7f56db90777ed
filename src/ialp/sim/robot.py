"""TIAGo++ (or TIAGo) from the installed ``example-robot-data`` files: the URDF converted for
MuJoCo at load time, and its kinematics in Pinocchio.

Nothing converted is committed: :func:`mujoco_urdf` reads the package's URDF and applies the
conversion steps MuJoCo needs (DESIGN.md §4) every time a scene is built:

1. ``package://`` paths rewritten to the installed ``tiago_description`` folder;
2. ``.dae`` collision meshes (MuJoCo has no decoder) replaced by the link's STL visual mesh;
3. inertia tensors that are not positive definite (the antennas) replaced by their diagonal;
4. a ``<mujoco><compiler .../></mujoco>`` element that keeps visuals and every body;
5. Gazebo and transmission elements dropped (MuJoCo ignores them).

Mounting on a mobile base, the head camera and collision groups are the scene builder's part
(:mod:`ialp.sim.build`). :class:`Kinematics` is the Pinocchio side: forward kinematics and a
damped-least-squares inverse kinematics of the torso lift plus one 7-DoF arm, in the frame of
``base_footprint``.
"""

from __future__ import annotations

import functools
import logging
import os
import site
import sys
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from itertools import pairwise
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ialp.errors import ConfigError, UnknownNameError

if TYPE_CHECKING:
    import pinocchio

log = logging.getLogger(__name__)

__all__ = [
    "ROBOTS",
    "IKResult",
    "Kinematics",
    "RobotSpec",
    "description_dir",
    "hand_geometry",
    "mujoco_urdf",
    "reachability_map",
]


@dataclass(frozen=True)
class RobotSpec:
    """One robot of ``example-robot-data``: its URDF and the names ialp drives."""

    name: str
    urdf: str  # relative to the tiago_description folder
    arms: tuple[str, ...]  # "right", "left"
    camera_link: str = "xtion_rgb_optical_frame"

    def arm_joints(self, arm: str) -> tuple[str, ...]:
        prefix = f"arm_{arm}_" if len(self.arms) > 1 else "arm_"
        return tuple(f"{prefix}{i}_joint" for i in range(1, 8))

    def grasp_frame(self, arm: str) -> str:
        return f"hand_{arm}_grasping_frame" if len(self.arms) > 1 else "hand_grasping_frame"

    def hand_prefix(self, arm: str) -> str:
        return f"hand_{arm}_" if len(self.arms) > 1 else "hand_"


ROBOTS: dict[str, RobotSpec] = {
    "tiago_dual": RobotSpec("tiago_dual", "robots/tiago_dual.urdf", ("right", "left")),
    "tiago": RobotSpec("tiago", "robots/tiago.urdf", ("right",)),
}


def robot_spec(name: str) -> RobotSpec:
    if name not in ROBOTS:
        raise UnknownNameError("robot", name, ROBOTS)
    return ROBOTS[name]


def description_dir() -> Path:
    """The installed ``tiago_description`` folder of ``example-robot-data``
    (``IALP_ROBOT_DATA`` overrides: a folder holding ``robots/tiago_description``)."""
    roots: list[Path] = []
    if os.environ.get("IALP_ROBOT_DATA"):
        roots.append(Path(os.environ["IALP_ROBOT_DATA"]))
    for p in [*site.getsitepackages(), site.getusersitepackages(), *sys.path]:
        roots.append(Path(p) / "cmeel.prefix" / "share" / "example-robot-data")
    roots.append(Path(sys.prefix) / "share" / "example-robot-data")
    for r in roots:
        d = r / "robots" / "tiago_description"
        if (d / "robots").is_dir():
            return d
    raise ConfigError(
        "the TIAGo description of example-robot-data is not installed: run "
        "`bash scripts/install.sh` (or `pip install example-robot-data`), or point "
        "IALP_ROBOT_DATA at a folder holding robots/tiago_description"
    )


@functools.lru_cache(maxsize=4)
def mujoco_urdf(robot: str = "tiago_dual") -> str:
    """The robot's URDF, converted for MuJoCo (see the module docstring), as XML text."""
    spec = robot_spec(robot)
    root_dir = description_dir()
    text = (root_dir / spec.urdf).read_text()
    text = text.replace("package://example-robot-data/robots/tiago_description/", f"{root_dir}/")
    root = ET.fromstring(text)
    for tag in ("gazebo", "transmission"):
        for e in root.findall(tag):
            root.remove(e)
    swapped = fixed = 0
    for link in root.findall("link"):
        stl = [
            m.get("filename", "")
            for m in (v.find("geometry/mesh") for v in link.findall("visual"))
            if m is not None and m.get("filename", "").lower().endswith(".stl")
        ]
        for c in link.findall("collision"):
            mesh = c.find("geometry/mesh")
            if mesh is not None and mesh.get("filename", "").lower().endswith(".dae"):
                if stl:
                    mesh.set("filename", stl[0])
                else:
                    link.remove(c)
                swapped += 1
        inertia = link.find("inertial/inertia")
        if inertia is not None:
            g = {k: float(inertia.get(k, 0.0)) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
            tensor = np.array(
                [
                    [g["ixx"], g["ixy"], g["ixz"]],
                    [g["ixy"], g["iyy"], g["iyz"]],
                    [g["ixz"], g["iyz"], g["izz"]],
                ]
            )
            if np.linalg.eigvalsh(tensor).min() <= 0:
                for k in ("ixy", "ixz", "iyz"):
                    inertia.set(k, "0")
                for k in ("ixx", "iyy", "izz"):
                    inertia.set(k, str(max(abs(g[k]), 1e-9)))
                fixed += 1
    mj = ET.SubElement(root, "mujoco")
    ET.SubElement(
        mj,
        "compiler",
        discardvisual="false",
        fusestatic="false",
        strippath="false",
        balanceinertia="true",
    )
    log.debug("%s: %d .dae collision meshes swapped, %d inertias fixed", robot, swapped, fixed)
    return ET.tostring(root, encoding="unicode")


@dataclass(frozen=True)
class IKResult:
    ok: bool
    q: np.ndarray  # torso lift + 7 arm joints
    error: float  # position error, metres
    iterations: int


class Kinematics:
    """Pinocchio kinematics of the torso lift and one arm (base_footprint at the origin)."""

    def __init__(self, robot: str = "tiago_dual", arm: str = "right") -> None:
        import pinocchio as pin

        self.spec = robot_spec(robot)
        if arm not in self.spec.arms:
            raise UnknownNameError(f"arm of {robot}", arm, self.spec.arms)
        full = pin.buildModelFromUrdf(str(description_dir() / self.spec.urdf))
        self.joints = ("torso_lift_joint", *self.spec.arm_joints(arm))
        lock = [full.getJointId(n) for n in full.names[1:] if n not in self.joints]
        self.model: pinocchio.Model = pin.buildReducedModel(full, lock, pin.neutral(full))
        self.data = self.model.createData()
        self.frame = self.model.getFrameId(self.spec.grasp_frame(arm))
        tool = f"arm_{arm}_tool_link" if len(self.spec.arms) > 1 else "arm_tool_link"
        self._tool = self.model.getFrameId(tool)
        self.lower = np.array(self.model.lowerPositionLimit)
        self.upper = np.array(self.model.upperPositionLimit)
        self._pin = pin

    def arm_points(self, q: np.ndarray, step: float = 0.03) -> np.ndarray:
        """Points along the arm from the upper arm through the wrist to the grasping frame
        (base frame, spaced ``step``) at joint positions ``q``: the links a collision check of
        an IK solution tests."""
        pin = self._pin
        pin.framesForwardKinematics(self.model, self.data, np.asarray(q, float))
        nodes = [np.array(self.data.oMi[j].translation) for j in range(4, self.model.njoints)]
        nodes.append(np.array(self.data.oMf[self._tool].translation))
        nodes.append(np.array(self.data.oMf[self.frame].translation))
        out = [nodes[0]]
        for a, b in pairwise(nodes):
            n = max(1, int(np.linalg.norm(b - a) / step))
            out += [a + (b - a) * k / n for k in range(1, n + 1)]
        return np.array(out)

    def fk(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Position and rotation of the grasping frame in the base frame."""
        pin = self._pin
        pin.framesForwardKinematics(self.model, self.data, np.asarray(q, float))
        m = self.data.oMf[self.frame]
        return np.array(m.translation), np.array(m.rotation)

    def ik(
        self,
        target: np.ndarray,
        approach: np.ndarray | None = None,
        *,
        rotation: np.ndarray | None = None,
        q0: np.ndarray | None = None,
        tol: float = 0.01,
        iters: int = 150,
        restarts: int = 4,
        seed: int = 0,
    ) -> IKResult:
        """Joint positions putting the grasping frame at ``target`` (base frame) with its
        x axis (the direction out of the palm) along ``approach`` when given, or with the whole
        ``rotation`` (3x3, base frame); damped least squares with random restarts inside the
        joint limits."""
        pin = self._pin
        target = np.asarray(target, float)
        axis = None
        if approach is not None and np.linalg.norm(approach) > 1e-9:
            axis = np.asarray(approach, float) / np.linalg.norm(approach)
        rng = np.random.default_rng(seed)
        best: IKResult | None = None
        starts = [np.clip(q0, self.lower, self.upper)] if q0 is not None else []
        starts.append((self.lower + self.upper) / 2)
        starts += [rng.uniform(self.lower, self.upper) for _ in range(restarts)]
        eye3, eye6 = 1e-3 * np.eye(3), 1e-3 * np.eye(6)
        for start in starts:
            q = start.copy()
            history: list[float] = []
            for it in range(iters):
                pin.framesForwardKinematics(self.model, self.data, q)
                m = self.data.oMf[self.frame]
                err_p = target - m.translation
                J = pin.computeFrameJacobian(
                    self.model, self.data, q, self.frame, pin.LOCAL_WORLD_ALIGNED
                )
                rows = [J[:3]]
                errs = [err_p]
                err_a = np.zeros(3)
                if rotation is not None:
                    err_a = pin.log3(rotation @ m.rotation.T)
                    rows.append(J[3:] * 0.3)
                    errs.append(err_a * 0.3)
                elif axis is not None:
                    x = m.rotation[:, 0]
                    err_a = np.array(  # x × axis, written out (np.cross is slow on 3-vectors)
                        [
                            x[1] * axis[2] - x[2] * axis[1],
                            x[2] * axis[0] - x[0] * axis[2],
                            x[0] * axis[1] - x[1] * axis[0],
                        ]
                    )
                    rows.append(J[3:] * 0.3)
                    errs.append(err_a * 0.3)
                dist = float(np.sqrt(err_p @ err_p))
                if dist < tol and float(np.sqrt(err_a @ err_a)) < 0.1:
                    return IKResult(True, q, dist, it)
                # stalled at the edge of the workspace: 20 more iterations gained < 0.1 mm
                history.append(dist + float(np.sqrt(err_a @ err_a)))
                if it >= 40 and history[-21] - history[-1] < 1e-4:
                    break
                Jm = np.vstack(rows) if len(rows) > 1 else rows[0]
                e = np.concatenate(errs) if len(errs) > 1 else errs[0]
                damp = eye6 if len(e) == 6 else eye3
                dq = Jm.T @ np.linalg.solve(Jm @ Jm.T + damp, e)
                q = np.clip(q + np.clip(dq, -0.3, 0.3), self.lower, self.upper)
            err = float(np.linalg.norm(target - self.fk(q)[0]))
            if best is None or err < best.error:
                best = IKResult(False, q, err, iters)
        return best  # type: ignore[return-value]  # one start at least


def hand_geometry(robot: str = "tiago_dual", arm: str = "right") -> Any:
    """The hand of ``robot``'s ``arm`` measured from its URDF
    (:meth:`ialp.grounding.grasps.HandGeometry.from_model`)."""
    from ialp.grounding.grasps import HandGeometry

    spec = robot_spec(robot)
    return HandGeometry.from_model(
        description_dir() / spec.urdf,
        spec.grasp_frame(arm),
        spec.hand_prefix(arm),
        source=f"{robot}:{spec.hand_prefix(arm)}*",
    )


def reachability_map(
    robot: str = "tiago_dual",
    arm: str = "right",
    params: Any = None,
    *,
    directory: Path | None = None,
    progress: Any = None,
) -> Any:
    """The cached reachability map of ``robot``'s torso and ``arm``
    (:func:`ialp.grounding.reachability.load_or_build`, keyed by the URDF's bytes)."""
    from ialp.grounding.reachability import load_or_build

    kin = Kinematics(robot, arm)
    text = (description_dir() / kin.spec.urdf).read_bytes()
    return load_or_build(
        kin.model, kin.frame, text, f"{robot}-{arm}", params, directory=directory, progress=progress
    )
