"""Simulated sensors: the ONE place where MuJoCo sensor values become controller inputs.

The controller reads only :class:`SensorReadings`. Conventions:

- **Wrenches** (wrist and ankle force/torque sensors) are the wrench applied TO
  THE ROBOT (the part above the sensor, towards the pelvis) BY what lies beyond
  the sensor (the hand or foot and what it touches), expressed in the WORLD
  frame, the torque taken about the sensor point. This is the convention of
  the paper and of :mod:`wbc.models.zmp`. A standing robot's ankles read
  about ``+(M - m_feet) g`` upwards; a hanging hand reads its own weight
  downwards (``-m_hand g``, see :attr:`wbc.robot.mujoco_model.FTSensor.mass_below`),
  and a held box adds its share of the box weight, downwards.
  MuJoCo's ``force``/``torque`` sensors give the opposite (the wrench of the
  parent on the child subtree) in the site frame: :func:`_site_wrench` negates and rotates.
- **IMU** at the pelvis: angular velocity [rad/s] and proper acceleration
  [m/s^2] (gravity included: ``+g`` up at rest) in the IMU (pelvis) frame, and the
  orientation quaternion ``xyzw`` of the pelvis in the world.
- **Joint encoders** ``q``, ``v`` in Pinocchio order.
- **Base pose**: the free-flyer part of ``q`` (position, quaternion) and ``v``
  comes from the simulator's free joint. It stands in for a state estimator
  (IMU + leg odometry), which this project does not implement.

Timing: MuJoCo computes its sensors inside ``mj_step`` *before* integrating, so
after a step the F/T and IMU values (and the sensor points) belong to the state
one physics step earlier than ``q``, ``v``: a 1 ms sensor delay at 1 kHz.

Noise, bias and dropout are optional (:class:`SensorNoise`, default off).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np
from pydantic import Field

from wbc.config.loader import StrictModel
from wbc.robot.mujoco_model import FT_ROLES, MujocoModel

Vec3 = tuple[float, float, float]


class SensorNoise(StrictModel):
    """Sensor imperfections, all off by default.

    Attributes:
        force_std: white noise on each force component [N].
        torque_std: white noise on each torque component [N m].
        force_bias: constant force bias in the world frame [N], added to every F/T sensor.
        encoder_std: white noise on joint positions [rad].
        velocity_std: white noise on joint velocities [rad/s].
        gyro_std: white noise on the gyro [rad/s].
        accel_std: white noise on the accelerometer [m/s^2].
        ft_dropout: probability per tick that an F/T sensor repeats its previous reading.
        seed: random seed.
    """

    force_std: float = Field(default=0.0, ge=0.0)
    torque_std: float = Field(default=0.0, ge=0.0)
    force_bias: Vec3 = (0.0, 0.0, 0.0)
    encoder_std: float = Field(default=0.0, ge=0.0)
    velocity_std: float = Field(default=0.0, ge=0.0)
    gyro_std: float = Field(default=0.0, ge=0.0)
    accel_std: float = Field(default=0.0, ge=0.0)
    ft_dropout: float = Field(default=0.0, ge=0.0, le=1.0)
    seed: int = 0


@dataclass(frozen=True)
class Wrench:
    """A force/torque sensor reading (see the module docstring for the convention).

    Attributes:
        force: force applied to the robot [N], world frame, shape (3,).
        torque: torque applied to the robot about ``point`` [N m], world frame, shape (3,).
        point: sensor point in the world [m], shape (3,).
    """

    force: np.ndarray
    torque: np.ndarray
    point: np.ndarray


@dataclass(frozen=True)
class ImuReading:
    """Pelvis IMU.

    Attributes:
        gyro: angular velocity [rad/s], IMU frame, shape (3,).
        accel: proper acceleration [m/s^2], IMU frame, shape (3,) (``+g`` up at rest).
        quat: orientation of the IMU in the world, ``xyzw``, shape (4,).
    """

    gyro: np.ndarray
    accel: np.ndarray
    quat: np.ndarray


@dataclass(frozen=True)
class SensorReadings:
    """Everything the controller may know, at one instant.

    Attributes:
        time: simulation time [s].
        q: configuration, shape (nq,), Pinocchio order (base pose from the free joint).
        v: velocity, shape (nv,), Pinocchio order (base twist in the base frame).
        wrenches: F/T readings by role: ``left_wrist_ft``, ``right_wrist_ft``,
            ``left_ankle_ft``, ``right_ankle_ft``.
        imu: pelvis IMU.
    """

    time: float
    q: np.ndarray
    v: np.ndarray
    wrenches: dict[str, Wrench] = field(default_factory=dict)
    imu: ImuReading | None = None

    @property
    def left_wrist(self) -> Wrench:
        return self.wrenches["left_wrist_ft"]

    @property
    def right_wrist(self) -> Wrench:
        return self.wrenches["right_wrist_ft"]

    @property
    def left_ankle(self) -> Wrench:
        return self.wrenches["left_ankle_ft"]

    @property
    def right_ankle(self) -> Wrench:
        return self.wrenches["right_ankle_ft"]


def _site_wrench(
    mm: MujocoModel, role: str, xmat: np.ndarray, xpos: np.ndarray, sensordata: np.ndarray
) -> Wrench:
    """The F/T reading of ``role`` from MuJoCo's ``site_xmat``, ``site_xpos`` and
    ``sensordata`` (read once for the four sensors: each access builds a new array)."""
    s = mm.ft[role]
    R_world_site = xmat[s.site_id].reshape(3, 3)
    # MuJoCo: wrench of the parent on the child subtree, in the site frame. Negate: the
    # child subtree (hand/foot side) acting on the robot above the sensor.
    f = (-R_world_site).dot(sensordata[s.force_adr : s.force_adr + 3])
    tau = (-R_world_site).dot(sensordata[s.torque_adr : s.torque_adr + 3])
    return Wrench(force=f, torque=tau, point=xpos[s.site_id].copy())


class SensorReader:
    """Reads :class:`SensorReadings` from MuJoCo data, with optional noise.

    Args:
        mm: the MuJoCo model.
        noise: sensor imperfections (default none).
    """

    def __init__(self, mm: MujocoModel, noise: SensorNoise | None = None) -> None:
        self.mm = mm
        self.noise = noise or SensorNoise()
        self._rng = np.random.default_rng(self.noise.seed)
        self._last: dict[str, Wrench] = {}
        self._ft_noise = bool(self.noise.force_std or self.noise.torque_std) or any(
            self.noise.force_bias
        )

    def reset(self) -> None:
        self._rng = np.random.default_rng(self.noise.seed)
        self._last = {}

    def read(self, data: mujoco.MjData) -> SensorReadings:
        """Sensor values of ``data`` (after ``mj_step`` or ``mj_forward``)."""
        mm, nz = self.mm, self.noise
        qpos = data.qpos
        q = mm.q_from_qpos(qpos)
        v = mm.v_from_qvel(qpos, data.qvel, q)  # before the encoder noise is added to q
        if nz.encoder_std:
            q[7:] += self._rng.normal(0.0, nz.encoder_std, len(q) - 7)
        if nz.velocity_std:
            v[6:] += self._rng.normal(0.0, nz.velocity_std, len(v) - 6)
        wrenches = {}
        xmat, xpos, sensordata = data.site_xmat, data.site_xpos, data.sensordata
        for role in FT_ROLES:
            w = _site_wrench(mm, role, xmat, xpos, sensordata)
            if self._ft_noise:
                w = Wrench(
                    force=w.force + nz.force_bias + self._rng.normal(0.0, nz.force_std, 3),
                    torque=w.torque + self._rng.normal(0.0, nz.torque_std, 3),
                    point=w.point,
                )
            if nz.ft_dropout and role in self._last and self._rng.random() < nz.ft_dropout:
                w = self._last[role]
            self._last[role] = w
            wrenches[role] = w
        imu = mm.imu
        gyro = sensordata[imu.gyro_adr : imu.gyro_adr + 3].copy()
        accel = sensordata[imu.accel_adr : imu.accel_adr + 3].copy()
        w_, x_, y_, z_ = sensordata[imu.quat_adr : imu.quat_adr + 4]
        if nz.gyro_std:
            gyro += self._rng.normal(0.0, nz.gyro_std, 3)
        if nz.accel_std:
            accel += self._rng.normal(0.0, nz.accel_std, 3)
        return SensorReadings(
            time=float(data.time),
            q=q,
            v=v,
            wrenches=wrenches,
            imu=ImuReading(gyro=gyro, accel=accel, quat=np.array([x_, y_, z_, w_])),
        )
