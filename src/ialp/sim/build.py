"""Build a MuJoCo model of a scene with the robot in it (``mujoco.MjSpec``).

Each scene object becomes one body named after it, made of box/cylinder geoms named
``OBJECT/part``; loose objects get a free joint, drawers a slide joint and doors a hinge. The
robot's URDF (converted by :func:`ialp.sim.robot.mujoco_urdf`) is attached under a base body
with planar joints ``base_x``, ``base_y``, ``base_yaw``; its geoms are in collision group 2,
which touches the scene but not itself (the convex hulls of neighbouring links overlap). The
head camera ``head`` sits on ``xtion_rgb_optical_frame``, turned 180° about x (ROS optical
frames look along +z, MuJoCo cameras along -z). Shadows are off: offscreen rendering on the
CPU is six times faster without them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ialp.sim.robot import mujoco_urdf, robot_spec
from ialp.sim.scene import Scene, SceneError, SceneObject

__all__ = ["ROBOT_PREFIX", "BuiltScene", "Surface", "build_scene"]

ROBOT_PREFIX = "robot/"
_SCENE_GROUP = dict(contype=1, conaffinity=3)
_ROBOT_GROUP = dict(contype=2, conaffinity=1)


@dataclass(frozen=True)
class Surface:
    """A horizontal rectangle of an object that takes other objects, in the object's frame
    (``center`` x, y; ``half`` extents; ``z`` height of the top)."""

    owner: str
    center: tuple[float, float]
    half: tuple[float, float]
    z: float


@dataclass
class Part:
    kind: str  # box | cylinder | sphere | mesh
    pos: tuple[float, float, float]
    size: tuple[float, ...]
    name: str
    rgba: tuple[float, ...] | None = None
    euler: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass
class BuiltScene:
    """The compiled model and the names that link it back to the scene file."""

    scene: Scene
    model: Any  # mujoco.MjModel
    data: Any  # mujoco.MjData
    body_of: dict[str, int]
    object_of_body: dict[int, str]
    surfaces: dict[str, list[Surface]]
    free_qpos: dict[str, int]  # object -> qpos address of its free joint
    joint_qpos: dict[str, int]  # articulated object -> qpos address of its joint
    robot_qpos: dict[str, int]  # robot joint name (unprefixed) -> qpos address
    robot_geoms: np.ndarray
    robot_bodies: set[int]
    hand_bodies: dict[str, set[int]] = field(default_factory=dict)  # arm -> body ids
    build_seconds: float = 0.0

    def object_geoms(self, name: str) -> list[int]:
        b = self.body_of[name]
        return [g for g in range(self.model.ngeom) if self.model.geom_bodyid[g] == b]


def _sides_and_back(sx: float, sy: float, sz: float, t: float, c: tuple[float, ...]) -> list[Part]:
    """The two side panels and the back panel of a box open at its front (+x)."""
    out = [
        Part("box", (0, side * (sy / 2 - t), sz / 2), (sx / 2, t, sz / 2), f"side{side:+d}", c)
        for side in (-1, 1)
    ]
    out.append(Part("box", (-sx / 2 + t, 0, sz / 2), (t, sy / 2, sz / 2), "back", c))
    return out


def _parts(o: SceneObject) -> tuple[list[Part], list[Surface]]:
    sx, sy, sz = o.size
    c = o.color
    parts: list[Part] = []
    surf: list[Surface] = []
    s = o.shape
    if s in ("box", "wall", "static_box"):
        parts.append(Part("box", (0, 0, sz / 2), (sx / 2, sy / 2, sz / 2), "body", c))
        if s == "static_box":
            surf.append(Surface(o.name, (0, 0), (sx / 2, sy / 2), sz))
    elif s == "cylinder":
        parts.append(Part("cylinder", (0, 0, sz / 2), (sx / 2, sz / 2), "body", c))
    elif s == "bucket":
        r = sx / 2
        parts.append(Part("cylinder", (0, 0, 0.01), (r, 0.01), "bottom", c))
        n = 12
        wall = 2 * r * math.sin(math.pi / n) + 0.005
        for i in range(n):
            a = 2 * math.pi * i / n
            parts.append(
                Part(
                    "box",
                    ((r - 0.01) * math.cos(a), (r - 0.01) * math.sin(a), sz / 2),
                    (0.01, wall / 2, sz / 2),
                    f"wall{i}",
                    c,
                    (0, 0, a),
                )
            )
        parts.append(
            Part("box", (0, 0, sz + 0.07), (0.006, r, 0.006), "handle", (0.2, 0.2, 0.2, 1))
        )
        for side in (-1, 1):
            parts.append(
                Part(
                    "box",
                    (0, side * (r - 0.005), sz + 0.035),
                    (0.006, 0.006, 0.035),
                    f"bail{side:+d}",
                    (0.2, 0.2, 0.2, 1),
                )
            )
    elif s == "table":
        parts.append(Part("box", (0, 0, sz - 0.02), (sx / 2, sy / 2, 0.02), "top", c))
        leg = (sz - 0.04) / 2
        for i, (dx, dy) in enumerate(((1, 1), (1, -1), (-1, 1), (-1, -1))):
            parts.append(
                Part(
                    "box",
                    (dx * (sx / 2 - 0.05), dy * (sy / 2 - 0.05), leg),
                    (0.025, 0.025, leg),
                    f"leg{i}",
                    c,
                )
            )
        surf.append(Surface(o.name, (0, 0), (sx / 2, sy / 2), sz))
    elif s == "shelf":
        t = 0.01
        parts += _sides_and_back(sx, sy, sz, t, c)
        for i, z in enumerate((*o.levels, sz - t)):
            parts.append(Part("box", (0, 0, z), (sx / 2, sy / 2 - 2 * t, t), f"board{i}", c))
            if z < sz - t:
                surf.append(Surface(o.name, (t, 0), (sx / 2 - t, sy / 2 - 2 * t), z + t))
    elif s == "cabinet":
        t = 0.01
        parts += _sides_and_back(sx, sy, sz, t, c)
        parts.append(Part("box", (0, 0, sz - t), (sx / 2, sy / 2, t), "top", c))
        parts.append(Part("box", (sx / 2 - t, 0, 0.25), (t, sy / 2, 0.25), "front", c))
        parts.append(Part("box", (0, 0, 0.5), (sx / 2, sy / 2 - 2 * t, t), "shelf", c))
    elif s == "drawer":
        t = 0.008
        parts.append(Part("box", (0, 0, t), (sx / 2, sy / 2, t), "bottom", c))
        parts += _sides_and_back(sx, sy, sz, t, c)
        parts.append(
            Part(
                "box",
                (sx / 2 + 0.01, 0, sz / 2 + 0.01),
                (0.01, sy / 2 + 0.03, sz / 2 + 0.05),
                "front",
                c,
            )
        )
        parts.append(
            Part(
                "box",
                (sx / 2 + 0.05, 0, sz / 2 + 0.02),
                (0.012, 0.08, 0.012),
                "handle",
                (0.3, 0.3, 0.3, 1),
            )
        )
        for side in (-1, 1):
            parts.append(
                Part(
                    "box",
                    (sx / 2 + 0.03, side * 0.07, sz / 2 + 0.02),
                    (0.02, 0.008, 0.008),
                    f"post{side:+d}",
                    (0.3, 0.3, 0.3, 1),
                )
            )
        surf.append(Surface(o.name, (0, 0), (sx / 2 - 2 * t, sy / 2 - 2 * t), 2 * t))
    elif s == "coat_stand":
        r = sx / 2
        parts.append(Part("cylinder", (0, 0, 0.015), (r * 0.7, 0.015), "foot", c))
        parts.append(Part("cylinder", (0, 0, sz / 2), (0.02, sz / 2), "pole", c))
        parts.append(Part("sphere", (0, 0, sz), (0.035,), "knob", c))
        hz = sz - 0.4
        parts.append(Part("box", (0.1, 0, hz), (0.08, 0.15, 0.01), "hook_bar", c))
        surf.append(Surface(o.name, (0.1, 0), (0.08, 0.15), hz + 0.01))
    elif s == "door":
        w = sy
        parts.append(Part("box", (0, w / 2, sz / 2), (sx / 2, w / 2 - 0.005, sz / 2), "panel", c))
        parts.append(
            Part(
                "box",
                (sx / 2 + 0.05, w - 0.12, 1.0),
                (0.012, 0.07, 0.012),
                "handle",
                (0.75, 0.7, 0.4, 1),
            )
        )
        parts.append(
            Part(
                "box",
                (sx / 2 + 0.025, w - 0.12, 1.0),
                (0.025, 0.008, 0.008),
                "post",
                (0.75, 0.7, 0.4, 1),
            )
        )
    elif s == "person":
        r = sx / 2
        parts.append(Part("cylinder", (0, 0, 0.45), (r * 0.45, 0.45), "legs", (0.2, 0.2, 0.3, 1)))
        parts.append(Part("cylinder", (0, 0, 1.2), (r * 0.6, 0.3), "torso", c))
        parts.append(Part("sphere", (0, 0, sz - 0.12), (0.11,), "head", (0.9, 0.75, 0.6, 1)))
    elif s == "mesh":
        parts.append(Part("mesh", (0, 0, 0), (sx, sy, sz), "body", c))
    else:  # pragma: no cover - load_scene checks shapes
        raise SceneError(f"object {o.name!r}: shape {s!r} cannot be built")
    return parts, surf


def _support_z(scene: Scene, o: SceneObject, surfaces: dict[str, list[Surface]]) -> float:
    """Height of the bottom of ``o``: the top of the surface under its (x, y) on its support."""
    support = o.on or o.inside
    if not support:
        return o.pose[2]
    base = scene.object(support)
    best = None
    for s in surfaces.get(support, []):
        lx, ly = _to_local(base, o.pose[0], o.pose[1])
        inside = (
            abs(lx - s.center[0]) <= s.half[0] + 1e-6 and abs(ly - s.center[1]) <= s.half[1] + 1e-6
        )
        if inside and (best is None or s.z > best):
            best = s.z
    if best is None:
        raise SceneError(
            f"{scene.source}: object {o.name!r} is placed at ({o.pose[0]}, {o.pose[1]}), "
            f"outside every surface of {support!r}"
        )
    return base.pose[2] + best + 0.002


def _to_local(o: SceneObject, x: float, y: float) -> tuple[float, float]:
    dx, dy = x - o.pose[0], y - o.pose[1]
    c, s = math.cos(-o.pose[3]), math.sin(-o.pose[3])
    return c * dx - s * dy, s * dx + c * dy


def _quat_yaw(yaw: float) -> list[float]:
    return [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]


def build_scene(
    scene: Scene, *, width: int = 320, height: int = 240, fovy: float = 45.0
) -> BuiltScene:
    """Compile ``scene`` with its robot; see the module docstring."""
    import time

    import mujoco

    t0 = time.perf_counter()
    spec = mujoco.MjSpec()
    spec.modelname = scene.name
    spec.option.timestep = 0.004
    spec.option.noslip_iterations = 2
    spec.memory = 96 * 1024 * 1024  # contacts of a hand closing around an object
    spec.visual.quality.shadowsize = 0
    spec.visual.global_.offwidth = max(width, 640)
    spec.visual.global_.offheight = max(height, 480)
    spec.visual.headlight.ambient = [0.45, 0.45, 0.45]
    spec.visual.headlight.diffuse = [0.5, 0.5, 0.5]
    wb = spec.worldbody
    wb.add_light(pos=[0, 0, 2.8], dir=[0, 0, -1], diffuse=[0.6, 0.6, 0.6], castshadow=False)
    wb.add_light(pos=[2, -1.5, 2.8], dir=[-0.3, 0.2, -1], diffuse=[0.3, 0.3, 0.3], castshadow=False)
    if not any(
        o.shape == "static_box" and abs(o.pose[2] + o.size[2]) < 1e-6 for o in scene.objects
    ):
        # a scene without a floor of its own stands on a ground plane (scenery)
        wb.add_geom(
            name="ground",
            type=mujoco.mjtGeom.mjGEOM_PLANE,
            rgba=[0.7, 0.7, 0.68, 1],
            size=[scene.size[0] / 2 + 1, scene.size[1] / 2 + 1, 0.1],
            **_SCENE_GROUP,
        )
    surfaces: dict[str, list[Surface]] = {}
    parts_of: dict[str, list[Part]] = {}
    for o in scene.objects:
        parts_of[o.name], surfaces[o.name] = _parts(o)
    mesh_n = 0
    for o in scene.objects:
        z = _support_z(scene, o, surfaces) if (o.on or o.inside) else o.pose[2]
        pos = [o.pose[0], o.pose[1], z]
        yaw = o.pose[3]
        if o.shape == "door":  # the body's origin is the hinge, at the panel's -y edge
            pos = [
                pos[0] + math.sin(yaw) * o.size[1] / 2,
                pos[1] - math.cos(yaw) * o.size[1] / 2,
                z,
            ]
        body = wb.add_body(name=o.name, pos=pos, quat=_quat_yaw(yaw))
        if o.free:
            body.add_freejoint(name=f"{o.name}/free")
        elif o.articulation is not None:
            a = o.articulation
            kind = (
                mujoco.mjtJoint.mjJNT_SLIDE if a.joint == "slide" else mujoco.mjtJoint.mjJNT_HINGE
            )
            body.add_joint(
                name=f"{o.name}/joint",
                type=kind,
                axis=[1, 0, 0] if a.joint == "slide" else [0, 0, 1],
                range=list(a.range),
                limited=mujoco.mjtLimited.mjLIMITED_TRUE,
                damping=5.0,
                ref=0.0,
            )
        for p in parts_of[o.name]:
            g: dict[str, Any] = dict(name=f"{o.name}/{p.name}", pos=list(p.pos), **_SCENE_GROUP)
            if p.rgba is not None:
                g["rgba"] = list(p.rgba)
            if p.euler != (0.0, 0.0, 0.0):
                g["quat"] = _quat_yaw(p.euler[2])
            if p.kind == "box":
                g.update(type=mujoco.mjtGeom.mjGEOM_BOX, size=list(p.size))
            elif p.kind == "cylinder":
                g.update(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[p.size[0], p.size[1], 0])
            elif p.kind == "sphere":
                g.update(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[p.size[0], 0, 0])
            else:
                mesh_n += 1
                mname = f"mesh{mesh_n}"
                spec.add_mesh(name=mname, file=o.mesh, scale=list(p.size))
                g.update(type=mujoco.mjtGeom.mjGEOM_MESH, meshname=mname)
            if o.free:
                g.update(friction=[1.2, 0.02, 0.002], condim=4)
            body.add_geom(**g)
        if o.free:
            body.mass = o.mass  # type: ignore[attr-defined]
    # --- the robot ---
    rspec = mujoco.MjSpec.from_string(mujoco_urdf(scene.robot))
    for g in rspec.geoms:
        g.contype, g.conaffinity = _ROBOT_GROUP["contype"], _ROBOT_GROUP["conaffinity"]
    sx, sy, syaw = scene.start
    base = wb.add_body(name="robot_base", pos=[0, 0, 0])
    base.add_joint(name="base_x", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1, 0, 0])
    base.add_joint(name="base_y", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 1, 0])
    base.add_joint(name="base_yaw", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1])
    frame = base.add_frame()
    frame.attach_body(rspec.body("base_footprint"), ROBOT_PREFIX, "")
    rs = robot_spec(scene.robot)
    cam_body = spec.body(ROBOT_PREFIX + rs.camera_link)
    cam_body.add_camera(name="head", quat=[0, 1, 0, 0], fovy=fovy)
    model = spec.compile()
    data = mujoco.MjData(model)

    body_of = {
        o.name: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, o.name) for o in scene.objects
    }
    object_of_body = {b: n for n, b in body_of.items()}
    free_qpos = {
        o.name: int(
            model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"{o.name}/free")]
        )
        for o in scene.objects
        if o.free
    }
    joint_qpos = {
        o.name: int(
            model.jnt_qposadr[
                mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"{o.name}/joint")
            ]
        )
        for o in scene.objects
        if o.articulation is not None and not o.free
    }
    robot_qpos: dict[str, int] = {}
    for j in range(model.njnt):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) or ""
        if name.startswith(ROBOT_PREFIX):
            robot_qpos[name[len(ROBOT_PREFIX) :]] = int(model.jnt_qposadr[j])
        elif name.startswith("base_"):
            robot_qpos[name] = int(model.jnt_qposadr[j])
    base_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "robot_base")
    robot_bodies = {b for b in range(model.nbody) if _descends(model, b, base_id)}
    robot_geoms = np.array([g for g in range(model.ngeom) if model.geom_bodyid[g] in robot_bodies])
    hand_bodies: dict[str, set[int]] = {}
    for arm in rs.arms:
        prefix = ROBOT_PREFIX + rs.hand_prefix(arm)
        hand_bodies[arm] = {
            b
            for b in robot_bodies
            if (mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b) or "").startswith(prefix)
        }
    data.qpos[robot_qpos["base_x"]] = sx
    data.qpos[robot_qpos["base_y"]] = sy
    data.qpos[robot_qpos["base_yaw"]] = syaw
    for o in scene.objects:
        if o.name in joint_qpos and o.articulation is not None:
            data.qpos[joint_qpos[o.name]] = o.articulation.initial
    mujoco.mj_forward(model, data)
    return BuiltScene(
        scene=scene,
        model=model,
        data=data,
        body_of=body_of,
        object_of_body=object_of_body,
        surfaces=surfaces,
        free_qpos=free_qpos,
        joint_qpos=joint_qpos,
        robot_qpos=robot_qpos,
        robot_geoms=robot_geoms,
        robot_bodies=robot_bodies,
        hand_bodies=hand_bodies,
        build_seconds=time.perf_counter() - t0,
    )


def _descends(model: Any, body: int, ancestor: int) -> bool:
    while body > 0:
        if body == ancestor:
            return True
        body = int(model.body_parentid[body])
    return False
