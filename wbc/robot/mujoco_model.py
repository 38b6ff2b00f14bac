"""The MuJoCo view of a robot, built with ``mujoco.MjSpec`` from the same URDF as Pinocchio.

:func:`build_mujoco` turns a :class:`~wbc.robot.model.Robot` (and optionally a
:class:`~wbc.robot.world.WorldConfig`) into a :class:`MujocoModel`:

- the URDF is imported with ``fusestatic="false"`` so every URDF link stays a
  MuJoCo body of the same name (sensor and frame sites can sit on it), with
  explicit inertials only (``inertiafromgeom="false"``, no ``balanceinertia``,
  no ``boundmass``): the MuJoCo mass equals Pinocchio's exactly;
- ``package://`` mesh URIs are rewritten to absolute files (MuJoCo cannot
  resolve them);
- a free joint on the root body, a ground plane, world objects;
- one *general* actuator per actuated joint, ``tau = ctrl - kp q - kd qdot``
  (``gainprm = [1]``, ``biasprm = [0, -kp, -kd]``), force-limited by the effort
  limit. :meth:`MujocoModel.ctrl` turns joint targets into
  ``ctrl = kp q* + kd v* + tau_ff``, so the PD runs inside MuJoCo at every physics
  step and the damping term is integrated implicitly (``implicitfast``);
- sites with 3-axis ``force`` and ``torque`` sensors at both wrists and ankles,
  an IMU (gyro, accelerometer, framequat) at the pelvis, and a site for every
  frame role of the robot file (soles, hands, ...);
- the sole box (``sole`` of the robot file) replaces the URDF foot collisions;
- collision filtering by bit masks (see :data:`ROBOT_CONTYPE`): the robot collides
  with the world (floor, stands, object) but not with itself.

Sensor values are read and converted (sign, frame) in one place only:
:mod:`wbc.sim.sensors`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np
import pinocchio as pin

from wbc.errors import SimulationError
from wbc.models._common import norm
from wbc.robot.model import Robot
from wbc.robot.mujoco_slices import slice_collisions
from wbc.robot.mujoco_urdf import (
    ROBOT_CONAFFINITY,
    ROBOT_CONTYPE,
    body_of_frame,
    hand_collisions,
    quat_wxyz,
    urdf_text,
)
from wbc.robot.mujoco_world import (
    CONTACT_SOLREF,
    MIN_OBJECT_MASS,
    OBJECT_BODY,
    WORLD_CONAFFINITY,
    WORLD_CONTYPE,
    add_world,
)
from wbc.robot.world import WorldConfig

__all__ = [
    "ANKLE_ROLES",
    "CONTACT_SOLREF",
    "FT_ROLES",
    "MIN_OBJECT_MASS",
    "OBJECT_BODY",
    "ROBOT_CONAFFINITY",
    "ROBOT_CONTYPE",
    "SOLE_ROLES",
    "WORLD_CONAFFINITY",
    "WORLD_CONTYPE",
    "FTSensor",
    "ImuSensor",
    "MujocoModel",
    "build_mujoco",
]

#: Roles of ``robot.config.frames`` that carry a force/torque sensor.
FT_ROLES = ("left_wrist_ft", "right_wrist_ft", "left_ankle_ft", "right_ankle_ft")
#: MuJoCo's soft contacts let a squeezed box creep in the grasp under a steady load (it
#: turned 37 degrees over a walk); the no-slip pass after each solve removes the creep.
NOSLIP_ITERATIONS = 3
SOLE_ROLES = {"left": "left_sole", "right": "right_sole"}
ANKLE_ROLES = {"left": "left_ankle_ft", "right": "right_ankle_ft"}


@dataclass(frozen=True)
class FTSensor:
    """Addresses of one force/torque sensor.

    Attributes:
        role: role name in the robot file, e.g. ``"left_wrist_ft"``.
        frame: Pinocchio frame name of the sensor.
        site_id: MuJoCo site at the sensor frame.
        body_id: MuJoCo body the site sits on; the sensor measures the wrench between
            this body's subtree (the side away from the pelvis) and its parent.
        force_adr: start of the 3 force values in ``data.sensordata``.
        torque_adr: start of the 3 torque values in ``data.sensordata``.
        mass_below: mass carried below the sensor [kg] (the hand or foot, from the URDF:
            a robot-model value the controller may use to compensate the reading).
    """

    role: str
    frame: str
    site_id: int
    body_id: int
    force_adr: int
    torque_adr: int
    mass_below: float


@dataclass(frozen=True)
class ImuSensor:
    """Addresses of the pelvis IMU in ``data.sensordata`` (gyro, accelerometer, framequat)."""

    site_id: int
    gyro_adr: int
    accel_adr: int
    quat_adr: int


@dataclass
class MujocoModel:
    """A compiled MuJoCo model of a robot (and its world), with index maps to Pinocchio.

    Pinocchio order: ``q = [base pos (3), base quat xyzw (4), joints (n)]``,
    ``v = [base lin vel in base frame (3), base ang vel in base frame (3), joints (n)]``.
    MuJoCo free joint: ``qpos = [pos, quat wxyz]``, ``qvel = [lin vel in world, ang vel in body]``.

    Attributes:
        spec: the ``MjSpec`` it was compiled from (edit and recompile for variants).
        model: the compiled ``MjModel``.
        robot: the Pinocchio robot.
        world: the world configuration.
        qpos_index: MuJoCo qpos address of each actuated joint, shape (n,), Pinocchio order.
        qvel_index: MuJoCo qvel address of each actuated joint, shape (n,).
        actuator_index: MuJoCo actuator id of each actuated joint, shape (n,).
        kp: position gains [N m / rad], shape (n,), Pinocchio order.
        kd: damping gains [N m s / rad], shape (n,).
        effort_limit: actuator force limits [N m], shape (n,).
        root_qpos: address of the free joint in qpos (7 values).
        root_qvel: address of the free joint in qvel (6 values).
        root_body_id: MuJoCo body of the free-flyer (Pinocchio's root link).
        ft: force/torque sensors by role (see :data:`FT_ROLES`).
        imu: the pelvis IMU.
        frame_sites: MuJoCo site id of every frame role of the robot file.
        sole_geoms: sole box geom id by side ``"left"`` / ``"right"`` (when the robot uses one).
        foot_bodies: body ids of each foot's subtree (below the ankle sensor), by side.
        floor_geom: the ground plane geom id.
        object_body: MuJoCo body id of the object, or ``None``.
        object_qpos: qpos address of the object's free joint, or ``None``.
        object_qvel: qvel address of the object's free joint, or ``None``.
        stand_geoms: geom id of each stand, by name.
    """

    spec: mujoco.MjSpec
    model: mujoco.MjModel
    robot: Robot
    world: WorldConfig
    qpos_index: np.ndarray
    qvel_index: np.ndarray
    actuator_index: np.ndarray
    kp: np.ndarray
    kd: np.ndarray
    effort_limit: np.ndarray
    root_qpos: int
    root_qvel: int
    root_body_id: int
    ft: dict[str, FTSensor]
    imu: ImuSensor
    frame_sites: dict[str, int]
    sole_geoms: dict[str, int]
    foot_bodies: dict[str, list[int]]
    floor_geom: int
    object_body: int | None = None
    object_qpos: int | None = None
    object_qvel: int | None = None
    stand_geoms: dict[str, int] = field(default_factory=dict)
    #: the servo gains' per-joint scale now in effect (None: as built; :meth:`set_pd_scale`)
    _scale: np.ndarray | None = field(default=None, repr=False)

    @property
    def timestep(self) -> float:
        """Physics time step [s]."""
        return float(self.model.opt.timestep)

    @property
    def mass(self) -> float:
        """Total robot mass [kg] (object and world excluded)."""
        return float(self.model.body_subtreemass[self.root_body_id])

    def qpos_from_pin(self, q: np.ndarray, qpos: np.ndarray) -> None:
        """Write a Pinocchio configuration, shape (nq,), into MuJoCo ``qpos`` (in place)."""
        r = self.root_qpos
        qpos[r : r + 3] = q[0:3]
        qpos[r + 3 : r + 7] = (q[6], q[3], q[4], q[5])  # xyzw -> wxyz
        qpos[self.qpos_index] = q[7:]

    def qvel_from_pin(self, q: np.ndarray, v: np.ndarray, qvel: np.ndarray) -> None:
        """Write a Pinocchio velocity, shape (nv,), at configuration ``q`` into ``qvel``."""
        R = pin.Quaternion(np.asarray(q[3:7])).toRotationMatrix()
        r = self.root_qvel
        qvel[r : r + 3] = R @ v[0:3]  # MuJoCo: linear velocity in the world frame
        qvel[r + 3 : r + 6] = v[3:6]  # both: angular velocity in the body frame
        qvel[self.qvel_index] = v[6:]

    def q_from_qpos(self, qpos: np.ndarray) -> np.ndarray:
        """The Pinocchio configuration, shape (nq,), of a MuJoCo ``qpos``."""
        r = self.root_qpos
        w, x, y, z = qpos[r + 3 : r + 7]
        quat = np.array([x, y, z, w])
        quat /= norm(quat)
        return np.concatenate([qpos[r : r + 3], quat, qpos[self.qpos_index]])

    def v_from_qvel(
        self, qpos: np.ndarray, qvel: np.ndarray, q: np.ndarray | None = None
    ) -> np.ndarray:
        """The Pinocchio velocity, shape (nv,), of MuJoCo ``qpos``, ``qvel`` (``q``, shape
        (nq,): ``q_from_qpos(qpos)`` if the caller has it)."""
        if q is None:
            q = self.q_from_qpos(qpos)
        R = pin.Quaternion(q[3:7]).toRotationMatrix()
        r = self.root_qvel
        return np.concatenate([R.T @ qvel[r : r + 3], qvel[r + 3 : r + 6], qvel[self.qvel_index]])

    def set_pd_scale(self, model: mujoco.MjModel, scale: np.ndarray | None) -> None:
        """Scale each joint's servo gains (Pinocchio order; None: as built)."""
        if scale is None and self._scale is None:
            return
        if scale is not None and self._scale is not None and np.array_equal(scale, self._scale):
            return
        self._scale = None if scale is None else np.array(scale, dtype=float)
        s = np.ones(len(self.kp)) if scale is None else self._scale
        model.actuator_biasprm[self.actuator_index, 1] = -self.kp * s
        model.actuator_biasprm[self.actuator_index, 2] = -self.kd * s

    def ctrl(
        self,
        q_target: np.ndarray,
        v_target: np.ndarray | None = None,
        tau_ff: np.ndarray | None = None,
    ) -> np.ndarray:
        """Actuator inputs for joint targets, shape (nu,) in MuJoCo actuator order.

        Args:
            q_target: joint position targets [rad], shape (n,), Pinocchio order.
            v_target: joint velocity targets [rad/s], shape (n,), default zero.
            tau_ff: feed-forward torques [N m], shape (n,), default zero.
        """
        kp, kd = self.kp, self.kd
        if self._scale is not None:
            kp, kd = kp * self._scale, kd * self._scale
        u = kp * q_target
        if v_target is not None:
            u = u + kd * v_target
        if tau_ff is not None:
            u = u + tau_ff
        out = np.zeros(self.model.nu)
        out[self.actuator_index] = u
        return out


def _subtree(model: mujoco.MjModel, root: int) -> list[int]:
    out = [root]
    for b in range(root + 1, model.nbody):
        if model.body_parentid[b] in out:
            out.append(b)
    return out


def build_mujoco(
    robot: Robot,
    world: WorldConfig | None = None,
    timestep: float = 0.001,
    *,
    visual: bool = True,
    armature: float = 0.02,
) -> MujocoModel:
    """Build the MuJoCo model of a robot in a world.

    Args:
        robot: the Pinocchio robot (:func:`wbc.robot.model.load_robot`).
        world: floor, stands and object; default an empty floor with friction 1.
        timestep: physics time step [s].
        visual: keep the visual meshes (needed for rendering, not for physics).
        armature: rotor inertia added to every actuated joint [kg m^2]; it damps the
            fast modes of light distal joints and is what real geared motors have.

    Returns:
        The compiled model with index maps and sensor addresses.

    Raises:
        SimulationError: a mesh is missing or MuJoCo refuses the model.
    """
    world = world or WorldConfig()
    spec = mujoco.MjSpec.from_string(urdf_text(robot, visual))
    spec.modelname = robot.name
    spec.option.timestep = timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = 10.0  # stiffer friction: grasped boxes slip less
    spec.option.noslip_iterations = NOSLIP_ITERATIONS

    bodies = {b.name: b for b in spec.bodies if b.name}
    root = spec.worldbody.first_body()
    root.add_freejoint(name="root")
    T_root = pin.XYZQUATToSE3(robot.q_nominal[:7])
    root.pos = T_root.translation
    root.quat = quat_wxyz(T_root.rotation)

    for geom in spec.geoms:
        if geom.contype or geom.conaffinity:  # URDF collision geoms (visual ones have 0, 0)
            geom.contype, geom.conaffinity = ROBOT_CONTYPE, ROBOT_CONAFFINITY

    slice_collisions(
        spec, robot.config.collision_slices, ROBOT_CONTYPE, ROBOT_CONAFFINITY,
        source=robot.config.source,
    )  # fmt: skip
    # Sole boxes replace the foot collision meshes, whose hull is far smaller than the sole.
    sole = robot.config.sole
    sole_names: dict[str, str] = {}
    if sole.collision_box:
        for side, role in SOLE_ROLES.items():
            body_name, T = body_of_frame(robot, set(bodies), robot.frame(role))
            ankle_name, _ = body_of_frame(robot, set(bodies), robot.frame(ANKLE_ROLES[side]))
            for name in {body_name, ankle_name}:
                for geom in bodies[name].geoms:
                    geom.contype = geom.conaffinity = 0
            # The box's bottom face is the sole plane (z = 0 of the sole frame).
            centre = T.act(np.array([sole.center[0], sole.center[1], 0.5 * sole.thickness]))
            geom = bodies[body_name].add_geom(
                name=f"{side}_sole_box",
                type=mujoco.mjtGeom.mjGEOM_BOX,
                size=[0.5 * sole.length, 0.5 * sole.width, 0.5 * sole.thickness],
                pos=centre,
                quat=quat_wxyz(T.rotation),
                contype=ROBOT_CONTYPE,
                conaffinity=ROBOT_CONAFFINITY,
                rgba=[0.2, 0.2, 0.2, 0.6],
                group=3,
            )
            geom.mass = 0.0
            sole_names[side] = geom.name

    hand_collisions(robot, spec, bodies)
    pad = robot.config.hand_pad
    if pad is not None:  # massless contact studs on the hands (below the wrist F/T sensors)
        for side in ("left", "right"):
            body_name, T = body_of_frame(robot, set(bodies), robot.frame(f"{side}_hand"))
            points = pad.points if side == "left" or pad.right_points is None else pad.right_points
            for i, p in enumerate(points):
                geom = bodies[body_name].add_geom(
                    name=f"{side}_hand_pad_{i}",
                    type=mujoco.mjtGeom.mjGEOM_SPHERE,
                    size=[pad.radius, 0.0, 0.0],
                    pos=T.act(np.array(p)),
                    contype=ROBOT_CONTYPE,
                    conaffinity=ROBOT_CONAFFINITY,
                    rgba=[0.1, 0.1, 0.1, 0.9],
                    group=3,
                )
                geom.mass = 0.0

    # A site on every frame role; the F/T and IMU sensors sit on theirs.
    for role, frame in robot.config.frames.model_dump().items():
        body_name, T = body_of_frame(robot, set(bodies), frame)
        bodies[body_name].add_site(
            name=f"site_{role}", pos=T.translation, quat=quat_wxyz(T.rotation), size=[0.01]
        )
    for role in FT_ROLES:
        site = f"site_{role}"
        spec.add_sensor(
            name=f"{role}_force",
            type=mujoco.mjtSensor.mjSENS_FORCE,
            objtype=mujoco.mjtObj.mjOBJ_SITE,
            objname=site,
        )
        spec.add_sensor(
            name=f"{role}_torque",
            type=mujoco.mjtSensor.mjSENS_TORQUE,
            objtype=mujoco.mjtObj.mjOBJ_SITE,
            objname=site,
        )
    for kind, stype in (
        ("gyro", mujoco.mjtSensor.mjSENS_GYRO),
        ("accel", mujoco.mjtSensor.mjSENS_ACCELEROMETER),
        ("quat", mujoco.mjtSensor.mjSENS_FRAMEQUAT),
    ):
        spec.add_sensor(
            name=f"imu_{kind}", type=stype, objtype=mujoco.mjtObj.mjOBJ_SITE, objname="site_pelvis"
        )

    # Actuators, in Pinocchio joint order.
    joints = {j.name: j for j in spec.joints if j.name}
    kp = np.array([robot.pd_gains(j).kp for j in robot.joint_names])
    kd = np.array([robot.pd_gains(j).kd for j in robot.joint_names])
    limits = robot.effort_limits
    for i, name in enumerate(robot.joint_names):
        joint = joints.get(name)
        if joint is None:
            raise SimulationError(f"joint '{name}' of the Pinocchio model is missing in MuJoCo")
        joint.armature = armature
        # The URDF's own effort limits become joint force ranges on import and would clamp
        # the motors before the actuator's forcerange: both get the robot file's limits.
        joint.actfrclimited = mujoco.mjtLimited.mjLIMITED_TRUE
        joint.actfrcrange = [-limits[i], limits[i]]
        act = spec.add_actuator(name=f"{name}_act", target=name)
        act.trntype = mujoco.mjtTrn.mjTRN_JOINT
        act.gaintype = mujoco.mjtGain.mjGAIN_FIXED
        act.biastype = mujoco.mjtBias.mjBIAS_AFFINE
        act.gainprm = np.r_[1.0, np.zeros(9)]
        act.biasprm = np.r_[0.0, -kp[i], -kd[i], np.zeros(7)]
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.forcerange = [-limits[i], limits[i]]

    add_world(spec, world)
    try:
        model = spec.compile()
    except ValueError as exc:
        raise SimulationError(f"MuJoCo could not compile the {robot.name} model: {exc}") from exc
    return _index(spec, model, robot, world, kp, kd, limits, sole_names)


def _index(
    spec: mujoco.MjSpec,
    model: mujoco.MjModel,
    robot: Robot,
    world: WorldConfig,
    kp: np.ndarray,
    kd: np.ndarray,
    limits: np.ndarray,
    sole_names: dict[str, str],
) -> MujocoModel:
    def oid(kind: mujoco.mjtObj, name: str) -> int:
        i = int(mujoco.mj_name2id(model, kind, name))
        if i < 0:
            raise SimulationError(f"MuJoCo model has no {kind.name} '{name}'")
        return i

    J, B, S, G = (
        mujoco.mjtObj.mjOBJ_JOINT,
        mujoco.mjtObj.mjOBJ_BODY,
        mujoco.mjtObj.mjOBJ_SITE,
        mujoco.mjtObj.mjOBJ_GEOM,
    )
    jids = [oid(J, n) for n in robot.joint_names]
    root_joint = oid(J, "root")

    def sensor_adr(name: str) -> int:
        return int(model.sensor_adr[oid(mujoco.mjtObj.mjOBJ_SENSOR, name)])

    ft = {}
    for role in FT_ROLES:
        site = oid(S, f"site_{role}")
        ft[role] = FTSensor(
            role=role,
            frame=robot.frame(role),
            site_id=site,
            body_id=int(model.site_bodyid[site]),
            force_adr=sensor_adr(f"{role}_force"),
            torque_adr=sensor_adr(f"{role}_torque"),
            mass_below=float(model.body_subtreemass[model.site_bodyid[site]]),
        )
    imu = ImuSensor(
        site_id=oid(S, "site_pelvis"),
        gyro_adr=sensor_adr("imu_gyro"),
        accel_adr=sensor_adr("imu_accel"),
        quat_adr=sensor_adr("imu_quat"),
    )
    obj_body = obj_qpos = obj_qvel = None
    if world.object is not None:
        obj_body = oid(B, OBJECT_BODY)
        obj_joint = oid(J, "object_root")
        obj_qpos = int(model.jnt_qposadr[obj_joint])
        obj_qvel = int(model.jnt_dofadr[obj_joint])
    return MujocoModel(
        spec=spec,
        model=model,
        robot=robot,
        world=world,
        qpos_index=np.array([model.jnt_qposadr[j] for j in jids], dtype=int),
        qvel_index=np.array([model.jnt_dofadr[j] for j in jids], dtype=int),
        actuator_index=np.array(
            [oid(mujoco.mjtObj.mjOBJ_ACTUATOR, f"{n}_act") for n in robot.joint_names], dtype=int
        ),
        kp=kp,
        kd=kd,
        effort_limit=np.asarray(limits, dtype=float),
        root_qpos=int(model.jnt_qposadr[root_joint]),
        root_qvel=int(model.jnt_dofadr[root_joint]),
        root_body_id=int(model.jnt_bodyid[root_joint]),
        ft=ft,
        imu=imu,
        frame_sites={role: oid(S, f"site_{role}") for role in robot.config.frames.model_dump()},
        sole_geoms={side: oid(G, name) for side, name in sole_names.items()},
        foot_bodies={side: _subtree(model, ft[ANKLE_ROLES[side]].body_id) for side in ANKLE_ROLES},
        floor_geom=oid(G, "floor"),
        object_body=obj_body,
        object_qpos=obj_qpos,
        object_qvel=obj_qvel,
        stand_geoms={s.name: oid(G, f"stand_{s.name}") for s in world.stands},
    )
