"""Test bench: a robot in MuJoCo holding a box welded to both hands, moving, logged.

FOR MODEL VALIDATION ONLY (never in a scenario): the box is attached to the two hand
bodies (the bodies of the grasp frames, below the wrist sensors) by MuJoCo weld
equality constraints, activated at the hands' current relative pose, so the hands
carry it without a grasp controller. The box collides with the world (floor,
stands) but not with the robot. The robot tracks joint targets through the
simulator's PD; :data:`MOTIONS` gives sinusoids on legs (squat, sway), torso and
elbows so that the CoM accelerates in 3-D and the angular momentum changes.

Every tick :meth:`HeldBoxBench.step` logs the state *before* the physics step
(q, v) with the accelerations, sensor values and object state MuJoCo computed from
it (after ``mj_step`` the data's positions and sensors belong to the previous
state, ``qpos`` to the next one).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np
import pinocchio as pin

from wbc.errors import SimulationError
from wbc.robot.model import Robot, load_robot
from wbc.robot.world import ObjectConfig, StandConfig, WorldConfig
from wbc.sim.ground_truth import GroundTruth
from wbc.sim.sensors import SensorNoise, SensorReadings
from wbc.sim.simulation import Simulation
from wbc.validation.dynamics import pin_acceleration
from wbc.validation.posture import frame_poses, reach

WRISTS = ("left_wrist_ft", "right_wrist_ft")
ANKLES = ("left_ankle_ft", "right_ankle_ft")
HANDS = ("left_hand", "right_hand")

#: Arm joints the bench IK moves, per robot.
ARM_JOINTS = {
    "talos": [f"arm_{s}_{i}_joint" for s in ("left", "right") for i in range(1, 8)],
    "g1": [
        f"{s}_{j}_joint"
        for s in ("left", "right")
        for j in (
            "shoulder_pitch",
            "shoulder_roll",
            "shoulder_yaw",
            "elbow",
            "wrist_roll",
            "wrist_pitch",
            "wrist_yaw",
        )
    ],
}

#: Grasp points (left hand; the right one mirrored in y) [m], world, robot at the origin.
#: (G1: the grasp frame sits mid-hand, 7 cm past the rubber hand origin, robots/g1.yaml)
GRASP_POINT = {"talos": (0.30, 0.19, 0.86), "g1": (0.32, 0.15, 0.75)}


@dataclass(frozen=True)
class JointSinusoid:
    """``q_j(t) = q_j0 + gain * amplitude * sin(2 pi f t + phase)`` for each (joint, gain)."""

    joints: tuple[tuple[str, float], ...]
    amplitude: float  # [rad]
    frequency: float  # [Hz]
    phase: float = 0.0  # [rad]


def _squat(hip: str, knee: str, ankle: str, amp: float, f: float) -> JointSinusoid:
    legs = tuple(
        (j.format(s), g) for s in ("left", "right") for j, g in ((hip, -1), (knee, 2), (ankle, -1))
    )
    return JointSinusoid(legs, amp, f)


#: General motion per robot: squat, lateral sway, torso yaw and pitch, elbows.
MOTIONS: dict[str, list[JointSinusoid]] = {
    "talos": [
        _squat("leg_{}_3_joint", "leg_{}_4_joint", "leg_{}_5_joint", 0.04, 0.7),
        JointSinusoid(
            tuple(
                (f"leg_{s}_{i}_joint", g) for s in ("left", "right") for i, g in ((2, 1), (6, -1))
            ),
            0.03,
            0.45,
            0.5,
        ),
        JointSinusoid((("torso_1_joint", 1.0),), 0.12, 0.6, 1.0),
        JointSinusoid((("torso_2_joint", 1.0),), 0.03, 0.9, 2.0),
        JointSinusoid((("arm_left_4_joint", 1.0), ("arm_right_4_joint", 1.0)), 0.06, 0.8, 3.0),
    ],
    "g1": [
        _squat("{}_hip_pitch_joint", "{}_knee_joint", "{}_ankle_pitch_joint", 0.04, 0.7),
        JointSinusoid(
            tuple(
                (f"{s}_{j}_joint", g)
                for s in ("left", "right")
                for j, g in (("hip_roll", 1), ("ankle_roll", -1))
            ),
            0.03,
            0.45,
            0.5,
        ),
        JointSinusoid((("waist_yaw_joint", 1.0),), 0.12, 0.6, 1.0),
        JointSinusoid((("waist_pitch_joint", 1.0),), 0.03, 0.9, 2.0),
        JointSinusoid((("left_elbow_joint", 1.0), ("right_elbow_joint", 1.0)), 0.06, 0.8, 3.0),
    ],
}


def hold_posture(robot: Robot, grasp_point: Sequence[float] | None = None) -> np.ndarray:
    """Nominal posture, grasp frames at ``grasp_point`` and its mirror in y [m] (position IK)."""
    x, y, z = GRASP_POINT[robot.name] if grasp_point is None else grasp_point
    base = robot.q_nominal[:3]
    targets = {
        robot.frame("left_hand"): pin.SE3(np.eye(3), base * [1, 1, 0] + np.array([x, y, z])),
        robot.frame("right_hand"): pin.SE3(np.eye(3), base * [1, 1, 0] + np.array([x, -y, z])),
    }
    return reach(robot, robot.q_nominal, targets, ARM_JOINTS[robot.name], orientation_weight=0.0)


@dataclass
class BenchLog:
    """Per-tick arrays of a bench run (n ticks).

    Attributes:
        t: time [s], shape (n,).
        q, v, a: Pinocchio configuration, velocity, acceleration, shapes (n, nq), (n, nv), (n, nv).
        wrist_f, wrist_tau, wrist_p: wrist readings (left, right) [N], [N m], [m], shape (n, 2, 3).
        ankle_f, ankle_tau, ankle_p: ankle readings (left, right), shape (n, 2, 3).
        foot_com: CoM of each foot below its ankle sensor [m], shape (n, 2, 3).
        wrist_R: wrist sensor orientations, shape (n, 2, 3, 3).
        object_com, object_com_acc, object_dL: the box's true CoG [m], its acceleration
            [m/s^2], rate of angular momentum about it [N m], shape (n, 3) (nan without box).
        object_R: the box's true orientation, shape (n, 3, 3).
        true_cop: centre of pressure of the foot contacts (MuJoCo contacts) [m], shape (n, 3).
    """

    names = (
        "t", "q", "v", "a", "wrist_f", "wrist_tau", "wrist_p", "wrist_R", "ankle_f",
        "ankle_tau", "ankle_p", "foot_com", "object_com", "object_com_acc", "object_dL",
        "object_R", "true_cop",
    )  # fmt: skip
    rows: dict[str, list[np.ndarray]] = field(default_factory=dict)
    _arrays: dict[str, np.ndarray] = field(default_factory=dict)

    def append(self, **values: Any) -> None:
        self._arrays.clear()
        for k, val in values.items():
            self.rows.setdefault(k, []).append(np.asarray(val, dtype=float))

    def __getattr__(self, name: str) -> np.ndarray:
        if name not in BenchLog.names:
            raise AttributeError(name)
        if name not in self._arrays:  # stacked once, until the next append
            self._arrays[name] = np.array(self.rows.get(name, []))
        return self._arrays[name]

    def __len__(self) -> int:
        return len(self.rows.get("t", []))


def object_state(mm_model: mujoco.MjModel, data: mujoco.MjData, body: int, qvel_adr: int,
                 qvel: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """A free body's CoG [m], its acceleration [m/s^2], rate of angular momentum about it [N m].

    From MuJoCo's free-joint ``qacc`` (origin acceleration in the world, angular
    acceleration in the body frame) and the pre-step ``qvel``.
    """
    R = data.xmat[body].reshape(3, 3)
    w = R @ qvel[qvel_adr + 3 : qvel_adr + 6]
    alpha = R @ data.qacc[qvel_adr + 3 : qvel_adr + 6]
    r = data.xipos[body] - data.xpos[body]
    acc = data.qacc[qvel_adr : qvel_adr + 3] + np.cross(alpha, r) + np.cross(w, np.cross(w, r))
    Ri = data.ximat[body].reshape(3, 3)
    inertia = Ri @ np.diag(mm_model.body_inertia[body]) @ Ri.T
    return data.xipos[body].copy(), acc, inertia @ alpha + np.cross(w, inertia @ w)


def use_effort_limits(sim: Simulation) -> None:
    """Make the robot file's effort limits the only clamp on the joint torques.

    MuJoCo's URDF import keeps the URDF efforts as joint ``actuatorfrcrange``, which clamps
    the actuator torque at the joint below the robot file's ``effort_limits`` (Talos' elbow:
    17.9 N m instead of 150 N m; a held box then bends the arms). Until the simulator
    layer sets them, the benches set them on their own model instance.
    """
    m, mm = sim.model, sim.mm
    for name, limit in zip(sim.robot.joint_names, mm.effort_limit, strict=True):
        jid = int(mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name))
        m.jnt_actfrcrange[jid] = (-limit, limit)


class HeldBoxBench:
    """A robot holding (or about to hold) a box by weld constraints, in MuJoCo.

    Args:
        robot: robot name or model.
        box: the box (mass, size, CoG offset); its position is overwritten to sit between
            the hands; ``None`` for a bench without box.
        q_hold: posture, shape (nq,); default :func:`hold_posture`.
        stand: put a stand under the box (its top at the box bottom) and start with the box
            resting on it, welds off; else the box is welded from the start.
        noise: sensor noise of the simulated F/T sensors.
        weld_solref: weld constraint (time constant [s], damping ratio).
    """

    def __init__(
        self,
        robot: str | Robot = "talos",
        box: ObjectConfig | None = None,
        q_hold: np.ndarray | None = None,
        stand: bool = False,
        noise: SensorNoise | None = None,
        weld_solref: tuple[float, float] = (0.004, 1.0),
    ) -> None:
        self.robot = load_robot(robot) if isinstance(robot, str) else robot
        self.q_hold = hold_posture(self.robot) if q_hold is None else q_hold
        poses = frame_poses(self.robot, self.q_hold, [self.robot.frame(h) for h in HANDS])
        p_l, p_r = (poses[self.robot.frame(h)].translation for h in HANDS)
        self.grasp_centre = 0.5 * (p_l + p_r)
        stands: list[StandConfig] = []
        self.stand_top: float | None = None
        if box is not None:
            width = float(np.linalg.norm(p_l - p_r)) - 0.01
            box = box.model_copy(update={"position": tuple(self.grasp_centre)})
            box = box.model_copy(update={"size": (box.size[0], width, box.size[2])})
            if stand:
                bottom = self.grasp_centre[2] - 0.5 * box.size[2]
                self.stand_top = bottom
                stands.append(StandConfig(  # narrow in x: the tilted box clears it
                    name="pick", size=(0.12, 0.8 * width, bottom),
                    position=(self.grasp_centre[0], self.grasp_centre[1], 0.5 * bottom),
                ))  # fmt: skip
        self.box = box
        world = WorldConfig(stands=stands, object=box)
        self.sim = Simulation(self.robot, world, noise=noise)
        self.welds: list[int] = []
        if box is not None:
            self._add_welds(weld_solref)
        use_effort_limits(self.sim)
        self.log = BenchLog()
        self.reset(attach=box is not None and not stand)

    # -- model ----------------------------------------------------------------
    def _add_welds(self, solref: tuple[float, float]) -> None:
        """Recompile the simulation's model with (inactive) hand-box welds.

        Simulation has no hook to edit its MjSpec, so the new model and data are bound to
        it here (validation only; ids of bodies, sites and sensors do not change).
        """
        sim, mm = self.sim, self.sim.mm
        spec = mm.spec
        obj = spec.geom("object")
        obj.contype, obj.conaffinity = 0, 1  # the world collides with it, the robot does not
        self.hand_bodies = [int(mm.model.site_bodyid[mm.frame_sites[h]]) for h in HANDS]
        for h, b in zip(HANDS, self.hand_bodies, strict=True):
            spec.add_equality(
                name=f"weld_{h}",
                type=mujoco.mjtEq.mjEQ_WELD,
                objtype=mujoco.mjtObj.mjOBJ_BODY,
                name1=mujoco.mj_id2name(mm.model, mujoco.mjtObj.mjOBJ_BODY, b),
                name2="object",
                active=False,
                solref=list(solref),
            )
        model = spec.compile()
        mm.model = model
        sim.model, sim.data = model, mujoco.MjData(model)
        sim._truth = GroundTruth(mm, sim.data)  # see the docstring
        self.welds = [
            int(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_EQUALITY, f"weld_{h}")) for h in HANDS
        ]

    def reset(self, attach: bool = False) -> None:
        """Robot at rest at the hold posture, the box between the hands (welded if ``attach``)."""
        sim = self.sim
        sim.reset(self.q_hold)
        self.log = BenchLog()
        self.time0 = sim.time
        if self.box is None:
            return
        # The box fell (or sat) during the simulator's settling: put it between the hands.
        mm, data = sim.mm, sim.data
        poses = [data.site_xpos[mm.frame_sites[h]] for h in HANDS]
        adr = mm.object_qpos
        if adr is None or mm.object_qvel is None:
            raise SimulationError("the bench's MuJoCo model has no object")
        data.qpos[adr : adr + 3] = 0.5 * (poses[0] + poses[1])
        if self.stand_top is not None:  # resting on the stand (the hands sagged a little)
            data.qpos[adr + 2] = self.stand_top + 0.5 * self.box.size[2]
        data.qpos[adr + 3 : adr + 7] = (1.0, 0.0, 0.0, 0.0)
        data.qvel[mm.object_qvel : mm.object_qvel + 6] = 0.0
        mujoco.mj_forward(sim.model, data)
        if attach:
            self.attach()

    def attach(self) -> None:
        """Activate the welds at the hands' current pose relative to the box."""
        m, d = self.sim.model, self.sim.data
        b_o = self.sim.mm.object_body
        for eq, b_h in zip(self.welds, self.hand_bodies, strict=True):
            R_h = d.xmat[b_h].reshape(3, 3)
            rel_pos = R_h.T @ (d.xpos[b_o] - d.xpos[b_h])  # box origin in the hand frame
            q_rel = np.zeros(4)
            q_inv = np.zeros(4)
            mujoco.mju_negQuat(q_inv, d.xquat[b_h])
            mujoco.mju_mulQuat(q_rel, q_inv, d.xquat[b_o])
            m.eq_data[eq, 0:3] = 0.0  # anchor: the box origin
            m.eq_data[eq, 3:6] = rel_pos
            m.eq_data[eq, 6:10] = q_rel
            m.eq_data[eq, 10] = 1.0  # torquescale
            d.eq_active[eq] = 1

    def release(self) -> None:
        """Deactivate the welds."""
        for eq in self.welds:
            self.sim.data.eq_active[eq] = 0

    # -- stepping -------------------------------------------------------------
    def motion_target(self, t: float, ramp: float = 0.5) -> tuple[np.ndarray, np.ndarray]:
        """Joint position and velocity targets of :data:`MOTIONS` at time ``t`` [s].

        The amplitudes ramp in with ``t / ramp`` (smoothstep) so the motion starts at rest.
        """
        q = self.q_hold[7:].copy()
        v = np.zeros_like(q)
        u = min(max(t / ramp, 0.0), 1.0)
        s, ds = u * u * (3 - 2 * u), (6 * u * (1 - u) / ramp if t < ramp else 0.0)
        for m in MOTIONS[self.robot.name]:
            arg = 2 * np.pi * m.frequency * t + m.phase
            for joint, gain in m.joints:
                i = self.robot.joint_names.index(joint)
                q[i] += s * gain * m.amplitude * np.sin(arg)
                v[i] += (
                    gain
                    * m.amplitude
                    * (s * 2 * np.pi * m.frequency * np.cos(arg) + ds * np.sin(arg))
                )
        return q, v

    def step(self, q_target: np.ndarray, v_target: np.ndarray | None = None) -> SensorReadings:
        """One control period with joint targets, logged; returns the readings of that state."""
        sim, mm, d = self.sim, self.sim.mm, self.sim.data
        qpos, qvel = d.qpos.copy(), d.qvel.copy()
        t = sim.time
        sim.step(q_target, v_target)
        readings = sim.read_sensors()
        w = [readings.wrenches[r] for r in WRISTS]
        an = [readings.wrenches[r] for r in ANKLES]
        feet = [mm.ft[r].body_id for r in ANKLES]
        row: dict[str, Any] = dict(
            t=t,
            q=mm.q_from_qpos(qpos),
            v=mm.v_from_qvel(qpos, qvel),
            a=pin_acceleration(mm, qpos, qvel, d.qacc),
            wrist_f=[x.force for x in w], wrist_tau=[x.torque for x in w],
            wrist_p=[x.point for x in w],
            wrist_R=[d.site_xmat[mm.ft[r].site_id].reshape(3, 3) for r in WRISTS],
            ankle_f=[x.force for x in an], ankle_tau=[x.torque for x in an],
            ankle_p=[x.point for x in an],
            foot_com=[d.subtree_com[b] for b in feet],
        )  # fmt: skip
        cop = sim.ground_truth.foot_cop()
        row["true_cop"] = np.full(3, np.nan) if cop is None else cop
        if self.box is not None and mm.object_body is not None and mm.object_qvel is not None:
            com, acc, dl = object_state(sim.model, d, mm.object_body, mm.object_qvel, qvel)
            row.update(object_com=com, object_com_acc=acc, object_dL=dl,
                       object_R=d.xmat[mm.object_body].reshape(3, 3))  # fmt: skip
        self.log.append(**row)
        return readings

    def run_motion(self, duration: float, settle: float = 0.3) -> BenchLog:
        """Hold still for ``settle`` [s] (not logged), then :data:`MOTIONS` for ``duration`` [s]."""
        for _ in range(round(settle / self.sim.dt)):
            self.sim.step(self.q_hold[7:])
        self.log = BenchLog()
        t0 = self.sim.time
        for _ in range(round(duration / self.sim.dt)):
            self.step(*self.motion_target(self.sim.time - t0))
        return self.log
