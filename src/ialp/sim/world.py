"""The simulated room: a MuJoCo scene with TIAGo++, a head RGB-D camera and skills.

:class:`SimWorld` implements :class:`~ialp.world.base.World`. Its skills move the real robot
model: the base along a collision-free path on the room's grid (:mod:`ialp.sim.nav`), the
torso and arm joints to Pinocchio inverse-kinematics solutions, interpolated and checked for
collisions with the scene, the hand's fingers closed until they touch. Objects are loose
bodies under gravity: a grasp holds an object only if, after closing, at least two links of
the hand touch it (then the object rides with the hand); a released object is left to settle
and must come to rest on the surface it was put on. The drawer slides and the door turns on
their joints, carrying what lies in them.

What the planner may read is what the robot senses: the head camera's RGB, depth and instance
segmentation with intrinsics, pose and the point cloud (:class:`~ialp.observation.CameraFrame`),
its joints, gripper opening and base pose (``Observation.proprioception``), what its gripper
holds, and the results of its skills as failure codes. Until perception computes them from the
frames, the grounding predicates (``at find detected graspable reachable placeable``) and
``opened`` come from the simulator's state: every such fact has ``privileged`` in its source
and its evidence. Ground truth (object poses, joint states, the true base pose after a
localisation error, which faults were drawn) is for judging and the trace only:
:meth:`SimWorld.true_state` and :meth:`SimWorld.privileged`.
"""

from __future__ import annotations

import logging
import math
import os
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field, fields, replace
from typing import Any

import numpy as np

from ialp.errors import ConfigError, IalpError
from ialp.facts import Fact
from ialp.observation import CameraFrame, Observation, SkillResult
from ialp.pddl.logic import Atom
from ialp.pddl.model import GroundAction, State
from ialp.sim.motion import (
    _ARM_TUCK,
    _REACH,
    _Held,
    _SkillFailure,
)
from ialp.tasks import Task

log = logging.getLogger(__name__)

__all__ = ["SimConfig", "SimWorld", "make_sim_world"]


@dataclass(frozen=True)
class SimConfig:
    """Options of the simulated world (``--world-option KEY=VALUE``).

    ``noise`` switches on the seeded faults: a grasp slips with ``slip``, the base ends
    ``localisation`` metres (standard deviation) away from where it believes it is, and each
    skill named in ``failures`` (``"move=0.1,place=0.2"``) is interrupted with its probability
    (a drive stops halfway, other skills stop before they change anything) and reports what it
    sensed.
    """

    scene: str = ""  # "" = the task's scene, else the room; a name or a scene file
    robot: str = ""  # "" = the scene's robot; tiago_dual or tiago
    width: int = 320
    height: int = 240
    noise: bool = False
    slip: float = 0.1
    localisation: float = 0.03
    settle_seconds: float = 0.6
    failures: str = ""  # "SKILL=P,...": with noise, SKILL is interrupted with probability P
    perception: str = "map"  # map: find/at/detected from the robot's own map | privileged
    miss_rate: float = 0.0  # map perception: probability that a mask is missed
    confusion_rate: float = 0.0  # map perception: probability that a mask is mislabelled
    lookup: str = "minilm"  # map perception: minilm (text embeddings) | words
    shuffle: bool = False  # move the loose portable objects to seeded free spots at reset
    reach_samples: int = 2_000_000  # map perception: joint samples of each arm's reachability map

    def __post_init__(self) -> None:
        if not (16 <= self.width <= 1920 and 16 <= self.height <= 1080):
            raise ConfigError(
                f"camera size {self.width}x{self.height}: accepted 16..1920 x 16..1080"
            )
        if not 0.0 <= self.slip <= 1.0:
            raise ConfigError(f"slip must be a probability in [0, 1], got {self.slip}")
        self.failure_table()  # malformed entries fail here
        if self.perception not in ("privileged", "map"):
            raise ConfigError(f"perception {self.perception!r}; accepted: privileged, map")
        if self.lookup not in ("minilm", "words"):
            raise ConfigError(f"lookup {self.lookup!r}; accepted: minilm, words")
        for name in ("miss_rate", "confusion_rate"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ConfigError(f"{name} must be a probability in [0, 1]")
        if self.reach_samples < 1000:
            raise ConfigError(f"reach_samples must be >= 1000, got {self.reach_samples}")
        if not 0.0 <= self.localisation <= 0.5:
            raise ConfigError(f"localisation must be 0..0.5 m, got {self.localisation}")

    def failure_table(self) -> dict[str, float]:
        from ialp.errors import did_you_mean
        from ialp.sim.motion import INJECTED

        out: dict[str, float] = {}
        for item in (x.strip() for x in self.failures.split(",") if x.strip()):
            name, _, p = item.partition("=")
            name = name.strip()
            if name not in INJECTED:
                raise ConfigError(
                    f"failures: {name!r} is not a skill{did_you_mean(name, INJECTED)}"
                )
            try:
                value = float(p)
            except ValueError:
                raise ConfigError(f"failures: {item!r} must be SKILL=PROBABILITY") from None
            if not 0.0 <= value <= 1.0:
                raise ConfigError(f"failures: {name}={value} is not a probability in [0, 1]")
            out[name] = value
        return out


@dataclass
class _Robot:
    base: np.ndarray  # x, y, yaw: where the robot believes it is
    joints: dict[str, float] = field(default_factory=dict)


def _T(pos: np.ndarray, rot: np.ndarray) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3] = rot
    t[:3, 3] = pos
    return t


def _quat_to_mat(q: np.ndarray) -> np.ndarray:
    import mujoco

    m = np.zeros(9)
    mujoco.mju_quat2Mat(m, np.asarray(q, float))
    return m.reshape(3, 3)


def _mat_to_quat(r: np.ndarray) -> np.ndarray:
    import mujoco

    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.asarray(r, float).reshape(9))
    return q


class SimWorld:
    """The simulated room (see the module docstring)."""

    def __init__(self, config: SimConfig | None = None) -> None:
        self.name = "sim"
        self._base_config = config or SimConfig()
        self.config = self._base_config
        self._built: Any = None
        self._built_key: tuple[str, str, int, int] | None = None
        self._renderer: Any = None
        self._task: Task | None = None
        self._kin: dict[str, Any] = {}
        self.frames_log: list[tuple[int, str, CameraFrame]] = []
        self.path_log: list[tuple[float, float]] = []
        self._held: _Held | None = None
        self._detected: set[str] = set()
        self._reach_cache: dict[Any, Any] = {}
        self.mapper: Any = None  # ialp.grounding.MapPerception with perception="map"
        self.manip: Any = None  # ialp.grounding.ManipulationPerception with perception="map"
        self._reach_maps: dict[tuple[str, str, int], Any] = {}
        self._privileged = False
        self._truth_grid: Any = None

    # --- World protocol -----------------------------------------------------------------------
    def reset(
        self,
        task: Task,
        *,
        seed: int | None = None,
        scene: str | None = None,
        options: Mapping[str, Any] | None = None,
    ) -> Observation:
        cfg = _config_with(self._base_config, options or {})
        cfg = replace(cfg, scene=scene or cfg.scene or _task_scene(task) or "room")
        self.config = cfg
        self._setup(task, cfg)
        self._task = task
        self._rng = np.random.default_rng(0 if seed is None else seed)
        self._step = 0
        self._visited: list[str] = []
        self._detected: set[str] = set()
        self._held: _Held | None = None
        self._last: SkillResult | None = None
        self._private: dict[str, Any] = {}
        self._stamp = 0.0
        self.frames_log = []
        sx, sy, _syaw = self._built.scene.start
        self.path_log = [(sx, sy)]
        self._restore_initial()
        self._settle(0.3)
        if cfg.shuffle:
            self._shuffle(task)
        self.manip = None
        self.mapper = self._make_mapper(seed) if cfg.perception == "map" else None
        return self.observe()

    def observe(self) -> Observation:
        task = self._require()
        frame = self.render()
        self.frames_log.append((self._step, "observe", frame))
        if self.mapper is not None:
            self.mapper.integrate(frame, self._robot.base)
        percepts = self._percepts(task)
        pose = tuple(float(v) for v in self._robot.base)
        return Observation(
            step=self._step,
            objects=task.objects,
            percepts=tuple(percepts),
            frames=(frame,),
            robot_pose=pose,
            visited=tuple(self._visited),
            last_result=self._last,
            world=self.name,
            proprioception=self.proprioception(),
        )

    def execute(self, action: GroundAction) -> SkillResult:
        self._require()
        self._step += 1
        self._private = {}
        from ialp.sim import skills

        fn = skills.SKILLS.get(action.name)
        if action.name in ("stop", "alert"):
            res = SkillResult(action, True, ends_episode=True)
        elif fn is None:
            res = SkillResult(action, False, "not_understood")
        else:
            try:
                p = self.config.failure_table().get(action.name, 0.0) if self.config.noise else 0
                if p and self._rng.random() < p:
                    res = skills.interrupted(self, action)
                else:
                    res = fn(self, action)
            except _SkillFailure as f:
                res = SkillResult(action, False, f.code, f.about, f.durations)
                self._private.setdefault("why", f.why)
            except (IalpError, KeyError, ValueError) as e:  # objects or arity it cannot act on
                res = SkillResult(action, False, "not_understood")
                self._private["why"] = f"not an action of this world: {e}"
        self._stamp += sum(res.durations.values())
        self._last = res
        return res

    def true_state(self) -> State:
        task = self._require()
        atoms: set[Atom] = set()
        names = [o.name for o in task.objects]
        for n in names:
            for pred in ("on", "in"):
                for s in names:
                    if s != n and self._rests(n, s, pred):
                        atoms.add(Atom(pred, (n, s)))
        for p in self._percepts(task, truth=True):
            if p.value:
                atoms.add(p.atom)
        return State(frozenset(atoms))

    def privileged(self) -> dict[str, Any]:
        out = dict(self._private)
        if self._built is not None:
            out["true_base"] = [round(float(v), 3) for v in self._true_base()]
        return out

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        self._task = None

    # --- sensing ------------------------------------------------------------------------------
    def render(self) -> CameraFrame:
        """The head camera now: RGB, depth (metres), segmentation (object ids), intrinsics,
        pose, and labels id -> object name for the task's objects."""
        import mujoco

        b = self._built
        r = self._renderer_for()
        r.update_scene(b.data, camera="head")  # one scene, three passes
        rgb = r.render().copy()
        r.enable_depth_rendering()
        depth = r.render().astype(np.float32)
        depth[depth > 20.0] = 0.0  # nothing within range: no return, as on a real sensor
        r.disable_depth_rendering()
        r.enable_segmentation_rendering()
        seg_raw = r.render()
        r.disable_segmentation_rendering()
        geom = seg_raw[..., 0].astype(np.int64)
        kind = seg_raw[..., 1]
        body = np.where(
            (geom >= 0) & (kind == int(mujoco.mjtObj.mjOBJ_GEOM)),
            b.model.geom_bodyid[np.clip(geom, 0, None)],
            -1,
        )
        task_names = {o.name for o in self._require().objects}
        ids = {n: i + 1 for i, n in enumerate(sorted(task_names))}
        seg = np.zeros(body.shape, np.int32)
        for n, i in ids.items():
            bid = b.body_of.get(n)
            if bid is not None:
                seg[body == bid] = i
        cam = mujoco.mj_name2id(b.model, mujoco.mjtObj.mjOBJ_CAMERA, "head")
        h, w = depth.shape
        fovy = math.radians(float(b.model.cam_fovy[cam]))
        fy = (h / 2) / math.tan(fovy / 2)
        pos = b.data.cam_xpos[cam].copy()
        # MuJoCo cameras look along -z with y up; frames carry the optical convention
        rot = b.data.cam_xmat[cam].reshape(3, 3) @ np.diag([1.0, -1.0, -1.0])
        q = _mat_to_quat(rot)
        return CameraFrame(
            name="head",
            rgb=rgb,
            depth=depth,
            segmentation=seg,
            labels={i: n for n, i in ids.items()},
            intrinsics=(fy, fy, w / 2, h / 2),
            pose=(*(float(v) for v in pos), *(float(v) for v in q)),
            stamp=self._stamp,
        )

    def proprioception(self) -> dict[str, float]:
        out = {k: round(float(v), 4) for k, v in self._robot.joints.items()}
        for arm in self._spec.arms:
            out[f"gripper_{arm}_closed"] = round(self._closure.get(arm, 0.0), 3)
        return out

    # --- setup ---------------------------------------------------------------------------------
    def _setup(self, task: Task, cfg: SimConfig) -> None:
        from ialp.sim.build import build_scene
        from ialp.sim.robot import Kinematics, robot_spec
        from ialp.sim.scene import load_scene

        os.environ.setdefault("MUJOCO_GL", "egl")
        key = (cfg.scene, cfg.robot, cfg.width, cfg.height)
        if self._built is None or self._built_key != key:
            scene = load_scene(cfg.scene)
            if cfg.robot:
                scene = replace(scene, robot=cfg.robot, _index={})
            self._check_task(task, scene)
            if self._renderer is not None:
                self._renderer.close()
                self._renderer = None
            self._built = build_scene(scene, width=cfg.width, height=cfg.height)
            self._built_key = key
            self._spec = robot_spec(scene.robot)
            self._kin = {arm: Kinematics(scene.robot, arm) for arm in self._spec.arms}
            self._initial_qpos = self._built.data.qpos.copy()
            self._reach_cache = {}
            self._grid = self._make_grid()
        else:
            self._check_task(task, self._built.scene)

    def _check_task(self, task: Task, scene: Any) -> None:
        typed = scene.typed()
        for o in task.objects:
            if o.name not in typed:
                raise ConfigError(
                    f"task {task.name}: object {o.name!r} is not in scene {scene.name} "
                    f"({scene.source}); the scene has {', '.join(sorted(typed))}"
                )
            if typed[o.name] != o.type:
                raise ConfigError(
                    f"task {task.name}: object {o.name!r} is a {o.type} in the task but a "
                    f"{typed[o.name]} in scene {scene.name}"
                )

    def _restore_initial(self) -> None:
        import mujoco

        b = self._built
        b.data.qpos[:] = self._initial_qpos
        b.data.qvel[:] = 0
        sx, sy, syaw = b.scene.start
        self._robot = _Robot(np.array([sx, sy, syaw]))
        self._base_error = np.zeros(3)
        j = self._robot.joints
        j["torso_lift_joint"] = 0.15
        j["head_1_joint"] = 0.0
        j["head_2_joint"] = -0.3
        for arm in self._spec.arms:
            for name, v in zip(self._spec.arm_joints(arm), _ARM_TUCK, strict=True):
                j[name] = v
        self._closure = {arm: 0.0 for arm in self._spec.arms}
        self._joint_targets = {n: float(b.data.qpos[a]) for n, a in b.joint_qpos.items()}
        self._apply_robot()
        mujoco.mj_forward(b.model, b.data)

    def _shuffle(self, task: Task) -> None:
        """Move every loose portable object of the task that rests on a surface to a seeded
        free spot on a surface (another table, the same table elsewhere): a scene variant for
        benchmarks. What moved where goes to ``privileged``."""
        from ialp.sim import perception

        typed = {o.name: o.type for o in task.objects}
        surfaces = [
            n
            for n, t in typed.items()
            if task.domain.is_subtype(t, "surface") and self._built.surfaces.get(n) and n != "floor"
        ]
        moved = {}
        for name, t in typed.items():
            if t != "portable" or name not in self._built.free_qpos:
                continue
            support = next((s for s in surfaces if self._rests(name, s, "on")), None)
            if support is None:
                continue
            order = list(self._rng.permutation(surfaces))
            for target in order:
                spots = perception.find_spots(self, target, name)
                if not spots:
                    continue
                spot, _ = spots[int(self._rng.integers(len(spots)))]
                lo, _hi = self.object_aabb(name)
                adr = self._built.free_qpos[name]
                q = self._built.data.qpos
                q[adr : adr + 2] += spot[:2] - (lo[:2] + _hi[:2]) / 2
                q[adr + 2] += spot[2] + 0.005 - lo[2]
                moved[name] = target
                break
        self._settle(0.5)
        self._rasterise(self._grid)
        self._private["shuffled"] = moved

    def _make_grid(self) -> Any:
        from ialp.sim.nav import NavGrid

        b = self._built
        sx, sy = b.scene.size
        grid = NavGrid((-sx / 2 - 0.3, sx / 2 + 0.3, -sy / 2 - 0.3, sy / 2 + 0.3), 0.05)
        self._rasterise(grid)
        return grid

    def _rasterise(self, grid: Any) -> None:
        import mujoco

        b = self._built
        grid.clear()
        for g in range(b.model.ngeom):
            if b.model.geom_bodyid[g] in b.robot_bodies:
                continue
            owner = b.object_of_body.get(int(b.model.geom_bodyid[g]))
            if owner == "floor" or owner is None:
                continue
            if self._held is not None and owner == self._held.obj:
                continue
            pos = b.data.geom_xpos[g]
            rot = b.data.geom_xmat[g].reshape(3, 3)
            t = b.model.geom_type[g]
            size = b.model.geom_size[g]
            if t == mujoco.mjtGeom.mjGEOM_BOX:
                half = size.copy()
            elif t == mujoco.mjtGeom.mjGEOM_CYLINDER:
                half = np.array([size[0], size[0], size[1]])
            elif t == mujoco.mjtGeom.mjGEOM_SPHERE:
                half = np.array([size[0]] * 3)
            else:
                half = b.model.geom_rbound[g] * np.ones(3) * 0.7
            if pos[2] - abs(half[2]) > 1.6 or pos[2] + abs(half[2]) < 0.03:
                continue  # above the robot or flat on the floor
            grid.add_box(pos, half, rot)
        grid.inflate(0.33)
        grid.invalidate()
        self._truth_grid = None

    # --- robot state --------------------------------------------------------------------------
    def _true_base(self) -> np.ndarray:
        return self._robot.base + self._base_error

    def _apply_robot(self) -> None:
        """Write the robot's joints (and the true base pose) into the model, move what the
        hand holds with it, and hold articulated furniture at its targets."""
        import mujoco

        b = self._built
        q = b.data.qpos
        base = self._true_base()
        q[b.robot_qpos["base_x"]], q[b.robot_qpos["base_y"]], q[b.robot_qpos["base_yaw"]] = base
        for n, v in self._robot.joints.items():
            if n in b.robot_qpos:
                q[b.robot_qpos[n]] = v
        for arm in self._spec.arms:
            c = self._closure.get(arm, 0.0)
            prefix = self._spec.hand_prefix(arm)
            for n, a in b.robot_qpos.items():
                if n.startswith(prefix) and ("flex" in n or "virtual" in n):
                    q[a] = 0.79 * c
                elif n.startswith(prefix) and n.endswith("thumb_abd_joint"):
                    q[a] = 1.2 * c
        for n, v in self._joint_targets.items():
            q[b.joint_qpos[n]] = v
        mujoco.mj_kinematics(b.model, b.data)
        if self._held is not None:
            hand = self._hand_T(self._held.arms[0])
            T = hand @ self._held.rel
            adr = b.free_qpos[self._held.obj]
            q[adr : adr + 3] = T[:3, 3]
            q[adr + 3 : adr + 7] = _mat_to_quat(T[:3, :3])
            b.data.qvel[b.model.jnt_dofadr[self._free_joint(self._held.obj)] :][:6] = 0
        # poses, cameras and contacts only: a kinematic update needs no constraint solver
        # (with a hand closed around an object that would cost ~60 ms per call)
        mujoco.mj_kinematics(b.model, b.data)
        mujoco.mj_camlight(b.model, b.data)
        mujoco.mj_collision(b.model, b.data)

    def _free_joint(self, obj: str) -> int:
        import mujoco

        return mujoco.mj_name2id(self._built.model, mujoco.mjtObj.mjOBJ_JOINT, f"{obj}/free")

    def _settle(self, seconds: float) -> None:
        """Step the physics with the robot and the furniture joints held where they are."""
        import mujoco

        b = self._built
        n = max(1, int(seconds / b.model.opt.timestep))
        pinned = [a for a in b.robot_qpos.values()] + [b.joint_qpos[k] for k in self._joint_targets]
        pinned_vals = b.data.qpos[pinned].copy()
        dofs = self._pinned_dofs()
        for _ in range(n):
            mujoco.mj_step(b.model, b.data)
            b.data.qpos[pinned] = pinned_vals
            b.data.qvel[dofs] = 0
            if self._held is not None:
                self._apply_robot()
        mujoco.mj_kinematics(b.model, b.data)
        mujoco.mj_camlight(b.model, b.data)
        mujoco.mj_collision(b.model, b.data)

    def _pinned_dofs(self) -> list[int]:
        b = self._built
        m = b.model
        out = []
        for j in range(m.njnt):
            if m.jnt_type[j] != 0:  # not a free joint
                out.append(int(m.jnt_dofadr[j]))
        return out

    def _hand_T(self, arm: str) -> np.ndarray:
        import mujoco

        b = self._built
        bid = mujoco.mj_name2id(
            b.model, mujoco.mjtObj.mjOBJ_BODY, "robot/" + self._spec.grasp_frame(arm)
        )
        return _T(b.data.xpos[bid].copy(), b.data.xmat[bid].reshape(3, 3).copy())

    def _base_T(self, base: np.ndarray | None = None) -> np.ndarray:
        x, y, yaw = self._robot.base if base is None else base
        c, s = math.cos(yaw), math.sin(yaw)
        return _T(np.array([x, y, 0.0]), np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]))

    def object_T(self, name: str) -> np.ndarray:
        """Ground-truth pose of an object (privileged: judging, tests and the stand-in
        perception only)."""
        b = self._built
        bid = b.body_of[name]
        return _T(b.data.xpos[bid].copy(), b.data.xmat[bid].reshape(3, 3).copy())

    def object_aabb(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """World axis-aligned box of an object's geoms (privileged)."""
        import mujoco

        b = self._built
        lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
        for g in b.object_geoms(name):
            pos = b.data.geom_xpos[g]
            rot = b.data.geom_xmat[g].reshape(3, 3)
            size = b.model.geom_size[g]
            t = b.model.geom_type[g]
            if t == mujoco.mjtGeom.mjGEOM_BOX:
                half = size
            elif t == mujoco.mjtGeom.mjGEOM_CYLINDER:
                half = np.array([size[0], size[0], size[1]])
            elif t == mujoco.mjtGeom.mjGEOM_SPHERE:
                half = np.array([size[0]] * 3)
            else:
                half = np.full(3, b.model.geom_rbound[g])
            ext = np.abs(rot) @ half
            lo, hi = np.minimum(lo, pos - ext), np.maximum(hi, pos + ext)
        return lo, hi

    # --- geometry the skills and the stand-in perception share (privileged) -------------------
    def surfaces_world(self, name: str) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, float]]:
        """(center, axis_x, axis_y scaled by half extents..., z) of each surface of ``name`` in
        the world: returns (center xyz, rot 3x3, half xy, z)."""
        T = self.object_T(name)
        out = []
        for s in self._built.surfaces.get(name, []):
            c = T @ np.array([s.center[0], s.center[1], s.z, 1.0])
            out.append((c[:3], T[:3, :3], np.array(s.half), float(c[2])))
        return out

    def _rests(self, obj: str, support: str, pred: str) -> bool:
        """Whether ``obj`` rests on (``on``) or lies in (``in``) ``support`` (privileged)."""
        if self._held is not None and self._held.obj == obj:
            return False
        if obj not in self._built.free_qpos:
            return False
        so = self._built.scene.object(support)
        if pred == "in" and so.shape != "drawer":
            return False
        if pred == "on" and so.shape == "drawer":
            return False
        lo, hi = self.object_aabb(obj)
        p = (lo + hi) / 2
        for c, rot, half, z in self.surfaces_world(support):
            local = rot.T @ (np.array([p[0], p[1], z]) - c)
            if (
                abs(local[0]) <= half[0] + 0.02
                and abs(local[1]) <= half[1] + 0.02
                and abs(lo[2] - z) < 0.03
            ):
                return True
        return False

    def target_point(self, name: str, base: np.ndarray | None = None) -> np.ndarray:
        """Where the robot works on ``name``: its centre for loose objects; for furniture the
        point of its top (or handle) nearest the robot."""
        so = self._built.scene.object(name)
        lo, hi = self.object_aabb(name)
        if so.free:
            return (lo + hi) / 2
        if so.shape in ("drawer", "door"):
            return self.handle_point(name)
        surfs = self.surfaces_world(name)
        robot = (self._true_base() if base is None else base)[:2]
        if surfs and so.shape != "static_box":
            best = None
            for c, rot, half, z in surfs:
                if z > 1.25:
                    continue
                local = rot.T @ np.array([robot[0] - c[0], robot[1] - c[1], 0.0])
                inner = (
                    np.clip(local[:2], -half + 0.12, half - 0.12)
                    if np.all(half > 0.12)
                    else np.zeros(2)
                )
                pt = c + rot @ np.array([inner[0], inner[1], 0.0])
                d = np.linalg.norm(pt[:2] - robot)
                if best is None or d < best[0]:
                    best = (d, pt)
            if best is not None:
                return best[1]
        center = (lo + hi) / 2
        closest = np.clip(np.array([robot[0], robot[1], center[2]]), lo, hi)
        return np.array([closest[0], closest[1], min(hi[2], 1.0)])

    def handle_point(self, name: str) -> np.ndarray:
        import mujoco

        b = self._built
        gid = mujoco.mj_name2id(b.model, mujoco.mjtObj.mjOBJ_GEOM, f"{name}/handle")
        if gid < 0:
            lo, hi = self.object_aabb(name)
            return (lo + hi) / 2
        return b.data.geom_xpos[gid].copy()

    def front_axis(self, name: str) -> np.ndarray:
        """The object's local +x in the world (where a drawer opens to, where a door faces)."""
        return self.object_T(name)[:3, 0].copy()

    def standoff_for(
        self, name: str, standoff: tuple[float, float] = _REACH
    ) -> tuple[float, float]:
        """Where ``name`` should be in the base frame after ``move`` (ahead, left)."""
        so = self._built.scene.object(name)
        if so.type == "person":
            return (0.9, 0.0)
        if so.shape == "door":  # close: the handle moves away as the door swings out
            return (0.52, -0.15)
        if so.shape == "drawer":
            return (0.7, -0.2)  # from the front: it opens towards the robot
        if self._holding_heavy():  # both hands, the load close to the body
            return (0.47, 0.0)
        if so.type == "heavy":  # both hands: the object straight ahead
            return (standoff[0] + 0.05, 0.0)
        return standoff

    @contextmanager
    def privileged_only(self) -> Iterator[None]:
        """Within this block the world's geometry helpers read the simulator's state even
        with map perception (judging and the stand-in predicates)."""
        saved, self._privileged = self._privileged, True
        try:
            yield
        finally:
            self._privileged = saved

    def robot_near(self, name: str) -> bool:
        """Whether the robot itself senses it is near ``name``: from its map with map
        perception, else the stand-in's distance."""
        from ialp.sim import perception

        if self.mapper is not None and not self._privileged:
            if self._held is not None and self._held.obj == name:
                return True
            return bool(self.mapper.at(name, self._robot.base).value)
        return perception.near(self, name)

    def approach_poses(self, name: str, standoff: tuple[float, float] = _REACH) -> list[np.ndarray]:
        """Base poses from which the right hand works on ``name``, free on the grid, nearest
        path first (with map perception: the goal of the robot's own A* plan)."""
        standoff = self.standoff_for(name, standoff)
        if self.mapper is not None and not self._privileged:
            plan = self.map_plan(name, standoff)
            return [] if plan is None else [np.array([plan.goal.x, plan.goal.y, plan.goal.yaw])]
        p = self.target_point(name)
        start = tuple(self._true_base()[:2])
        so = self._built.scene.object(name)
        facing = None  # a drawer or door is worked on from its front
        if so.articulation is not None:
            f = -self.front_axis(name)
            facing = math.atan2(f[1], f[0])
        out = []
        for k in range(36):
            yaw = 2 * math.pi * k / 36
            if facing is not None and math.cos(yaw - facing) < math.cos(math.radians(35)):
                continue
            c, s = math.cos(yaw), math.sin(yaw)
            bx = p[0] - (c * standoff[0] - s * standoff[1])
            by = p[1] - (s * standoff[0] + c * standoff[1])
            if self._grid.is_free((bx, by)):
                d = self._grid.distance(start, (bx, by))
                if math.isfinite(d):
                    out.append((d, np.array([bx, by, yaw])))
        out.sort(key=lambda t: t[0])
        return [pose for _, pose in out]

    def collision_grid(self) -> Any:
        """The room's true obstacles inflated by the base's own radius (0.27 m): where the
        base would hit something (the simulator's physics, not the robot's knowledge)."""
        if self._truth_grid is None:
            from ialp.sim.nav import NavGrid

            g = NavGrid(self._grid.extent, self._grid.res)
            g.occupied = self._grid.occupied.copy()
            g.inflate(0.27)
            self._truth_grid = g
        return self._truth_grid

    def map_plan(self, name: str, standoff: tuple[float, float] = _REACH) -> Any:
        """The robot's own A* plan to a pose facing ``name`` (map perception)."""
        ahead = standoff[0]
        if self._is_a(name, "surface", "shelf"):  # measured to its edge, not 12 cm inside
            ahead -= 0.12
        return self.mapper.plan(
            name,
            self._robot.base,
            standoff=ahead,
            lateral=standoff[1],
            from_centre=self._is_item(name),
        )

    def _is_a(self, name: str, *kinds: str) -> bool:
        task = self._require()
        types = {o.name: o.type for o in task.objects}
        return name in types and any(task.domain.is_subtype(types[name], k) for k in kinds)

    def _is_item(self, name: str) -> bool:
        """Whether the task's domain types ``name`` as an item (the robot knows its task's
        types): the standoff is then measured from its centre, not its nearest face."""
        task = self._require()
        types = {o.name: o.type for o in task.objects}
        return name in types and task.domain.is_subtype(types[name], "item")

    def _make_mapper(self, seed: int | None) -> Any:
        """Map perception, and the sweep that seeds its map: the robot turns on the spot at
        its start, looking at three heights, as a robot is first shown its room."""
        from ialp.grounding import MapPerception, SimLabelRecognizer

        cfg = self.config
        embed = None
        if cfg.lookup == "minilm":
            from ialp.augment.embed import MiniLMEmbedder

            embed = MiniLMEmbedder().embed
        rec = SimLabelRecognizer(
            cfg.miss_rate, cfg.confusion_rate, seed=0 if seed is None else seed, embed=embed
        )
        mapper = MapPerception(
            rec,
            self._grid.extent,
            embed=embed,
            at_distance=lambda n: 1.3 if self._is_a(n, "person") else 1.0,
            vocabulary=[o.name for o in self._require().objects],
        )
        from ialp.grounding.clouds import CloudStore

        mapper.clouds = CloudStore()
        self.manip = self._make_manipulation(mapper)
        base = self._robot.base.copy()
        j = self._robot.joints
        for k in range(8):
            for tilt in (-0.25, -0.7, -1.0):
                self._robot.base = np.array([base[0], base[1], base[2] + k * math.pi / 4])
                self._base_error = np.zeros(3)
                j["head_2_joint"] = tilt
                self._apply_robot()
                mapper.integrate(self.render(), self._robot.base)
        self._robot.base = base
        j["head_2_joint"] = -0.3
        self._apply_robot()
        self._private["mapping_sweep"] = {"frames": 24, "voxels": len(mapper.map)}
        return mapper

    def _make_manipulation(self, mapper: Any) -> Any:
        """graspable/reachable/placeable from the robot's clouds and its model (the hand
        measured from the URDF, a cached reachability map per arm, IK)."""
        from ialp.grounding.manipulation import ManipulationPerception
        from ialp.grounding.reachability import ReachParams
        from ialp.sim.robot import hand_geometry, reachability_map

        robot = self._built.scene.robot
        maps = {}
        for arm in self._spec.arms:
            k = (robot, arm, self.config.reach_samples)
            if k not in self._reach_maps:
                self._reach_maps[k] = reachability_map(
                    robot, arm, ReachParams(samples=self.config.reach_samples)
                )
            maps[arm] = self._reach_maps[k]
        hands = {arm: hand_geometry(robot, arm) for arm in self._spec.arms}

        def free(xy: np.ndarray) -> np.ndarray:
            occ = mapper._grid()
            ij = np.floor((xy - [occ.extent[0], occ.extent[2]]) / occ.cell).astype(int)
            inside = (ij[:, 0] >= 0) & (ij[:, 0] < occ.blocked.shape[0])
            inside &= (ij[:, 1] >= 0) & (ij[:, 1] < occ.blocked.shape[1])
            ok = np.zeros(len(xy), bool)
            ok[inside] = ~occ.blocked[ij[inside, 0], ij[inside, 1]]
            return ok

        return ManipulationPerception(
            mapper,
            mapper.clouds,
            hands=hands,
            maps=maps,
            ik=lambda arm, p, a, base: self.ik(arm, p, a, base=base),
            arm_points=self._arm_points,
            kind=self._kind,
            free=free,
            goal=self._move_goal,
        )

    def _arm_points(self, arm: str, q: np.ndarray, base: np.ndarray) -> np.ndarray:
        """Points along ``arm`` at joints ``q`` in the world, from the base pose ``base``."""
        pts = self._kin[arm].arm_points(q)
        return pts @ self._base_T(base)[:3, :3].T + self._base_T(base)[:3, 3]

    def _move_goal(self, name: str) -> tuple[float, float, float] | None:
        """The base pose ``move`` would drive to for ``name`` (the robot's own A* goal)."""
        plan = self.map_plan(name, self.standoff_for(name))
        return None if plan is None else (plan.goal.x, plan.goal.y, plan.goal.yaw)

    def _kind(self, name: str) -> str:
        """What the task's types say ``name`` is, for manipulation perception."""
        if self._is_a(name, "heavy"):
            return "heavy"
        if self._is_a(name, "item"):
            return "item"
        if self._is_a(name, "openable"):
            return "openable"
        if self._is_a(name, "surface", "shelf"):
            return "surface"
        return "other"

    def two_hand_solutions(
        self, name: str, base: np.ndarray | None = None
    ) -> dict[str, tuple[Any, Any, Any, Any]] | None:
        """Both hands on opposite sides of ``name`` (a heavy object) from the base pose now:
        arm -> (pre-grasp q, grasp q, point, approach); ``None`` without a solution."""
        if len(self._spec.arms) < 2:
            return None
        lo, hi = self.object_aabb(name)
        c = (lo + hi) / 2
        T = self._base_T(base)
        left = T[:3, 1]
        r = float(max(hi[0] - lo[0], hi[1] - lo[1])) / 2
        so = self._built.scene.object(name)
        z = lo[2] + 0.85 * so.size[2]
        down = np.array([0.0, 0.0, -1.0])
        for tilt in (0.0, 1.0):  # straight in from the sides, then from above the rim
            out = {}
            for arm, side in (("right", -1.0), ("left", 1.0)):
                p = np.array([c[0], c[1], z]) + side * left * (r - 0.01)
                a = -side * left + tilt * down
                a = a / np.linalg.norm(a)
                at = self.ik(arm, p, a, base=base)
                pre = self.ik(arm, p - 0.1 * a, a, base=base)
                if not (at.ok and pre.ok):
                    break
                out[arm] = (pre.q, at.q, p, a)
            if len(out) == 2:
                return out
        return None

    def _holding_heavy(self) -> bool:
        return self._held is not None and len(self._held.arms) > 1

    def base_frame_point(self, p: np.ndarray, base: np.ndarray | None = None) -> np.ndarray:
        T = self._base_T(base)
        return (np.linalg.inv(T) @ np.array([*p, 1.0]))[:3]

    def ik(
        self,
        arm: str,
        p_world: np.ndarray,
        approach_world: np.ndarray | None,
        base: np.ndarray | None = None,
        rotation: np.ndarray | None = None,
        **solver: Any,
    ) -> Any:
        """Inverse kinematics of ``arm`` for a grasping-frame position in the world, from the
        base pose the robot believes it has (its plan is made in its own map frame);
        ``solver`` passes ``iters``/``restarts`` on to :meth:`Kinematics.ik`."""
        T = self._base_T(base)
        Ti = np.linalg.inv(T)
        p = (Ti @ np.array([*p_world, 1.0]))[:3]
        a = None if approach_world is None else Ti[:3, :3] @ approach_world
        q0 = np.array(
            [
                self._robot.joints["torso_lift_joint"],
                *(self._robot.joints[n] for n in self._spec.arm_joints(arm)),
            ]
        )
        # from a hypothetical base pose the answer depends on the geometry alone
        start = None if base is not None else q0
        return self._kin[arm].ik(p, a, rotation=rotation, q0=start, seed=0, **solver)

    def hand_rotation_base(self, arm: str) -> np.ndarray:
        """The hand's rotation in the base frame now."""
        return self._base_T()[:3, :3].T @ self._hand_T(arm)[:3, :3]

    # --- percepts -----------------------------------------------------------------------------
    def _percepts(self, task: Task, *, truth: bool = False) -> list[Fact]:
        from ialp.sim import perception

        return perception.percepts(self, task, truth=truth)

    def _require(self) -> Task:
        if self._task is None:
            raise ConfigError("the simulated world has no task: call reset(task) first")
        return self._task

    def _renderer_for(self) -> Any:
        import mujoco

        if self._renderer is None:
            self._renderer = mujoco.Renderer(
                self._built.model, self.config.height, self.config.width
            )
        return self._renderer


def _config_with(config: SimConfig, options: Mapping[str, Any]) -> SimConfig:
    accepted = {f.name: f for f in fields(SimConfig)}
    unknown = sorted(set(options) - set(accepted))
    if unknown:
        raise ConfigError(
            f"sim world: unknown option(s) {', '.join(unknown)}; accepted: {', '.join(accepted)}"
        )
    out = {}
    for k, v in options.items():
        default = getattr(config, k)
        try:
            if isinstance(default, bool):
                if isinstance(v, str):
                    if v.lower() not in ("1", "0", "true", "false", "on", "off", "yes", "no"):
                        raise ValueError(v)
                    v = v.lower() in ("1", "true", "on", "yes")
                out[k] = bool(v)
            elif isinstance(default, int):
                out[k] = int(v)
            elif isinstance(default, float):
                out[k] = float(v)
            else:
                out[k] = str(v)
        except (TypeError, ValueError):
            raise ConfigError(
                f"sim world: option {k}={v!r} must be a {type(default).__name__}"
            ) from None
    return replace(config, **out)


def _task_scene(task: Task) -> str:
    """The task's scene; a relative scene file is found next to the task file."""
    from pathlib import Path

    name = getattr(task, "scene", "") or ""
    if name.endswith(".toml") and not Path(name).is_absolute() and task.source:
        candidate = Path(task.source).parent / name
        if candidate.is_file():
            return str(candidate)
    return name


def make_sim_world(**options: Any) -> SimWorld:
    """The registry's factory (``WORLDS.make("sim", noise=True)``)."""
    return SimWorld(_config_with(SimConfig(), options))
