"""The simulation wrapper other parts of wbc build on.

A :class:`Simulation` owns one MuJoCo model and data. The controller loop is::

    sim = Simulation(robot, world, dt=0.001)
    sim.reset()
    while sim.time < T:
        readings = sim.read_sensors()       # the controller's only input
        q_target = controller(readings)
        sim.step(q_target)                  # PD in MuJoCo, one control period
    truth = sim.ground_truth                # evaluation only

Joint PD runs inside MuJoCo at every physics step (see
:mod:`wbc.robot.mujoco_model`): ``tau = kp (q* - q) + kd (v* - v) + tau_ff``,
clipped to the effort limits.
"""

from __future__ import annotations

import mujoco
import numpy as np

from wbc.errors import SimulationError
from wbc.robot.model import Robot
from wbc.robot.mujoco_model import MujocoModel, build_mujoco
from wbc.robot.world import WorldConfig
from wbc.sim.ground_truth import GroundTruth
from wbc.sim.sensors import SensorNoise, SensorReader, SensorReadings

#: Longest pre-simulation of :meth:`Simulation.reset` to reach the standing equilibrium [s].
SETTLE_S = 1.0
#: Joint damping multiplier during that pre-simulation.
SETTLE_DAMPING = 10.0


class Simulation:
    """A robot in a MuJoCo world, stepped at the control period.

    Args:
        robot: the Pinocchio robot.
        world: floor, stands and object (default: an empty floor).
        dt: control period [s]; each :meth:`step` advances the simulation by ``dt``.
        physics_dt: physics time step [s], default ``dt``; ``dt`` must be a multiple of it.
        noise: sensor imperfections (default none).
        visual: keep the visual meshes (for rendering).

    Attributes:
        mm: the MuJoCo model and its index maps.
        model: the ``MjModel``.
        data: the ``MjData`` (do not write it from a controller).
    """

    def __init__(
        self,
        robot: Robot,
        world: WorldConfig | None = None,
        dt: float = 0.001,
        *,
        physics_dt: float | None = None,
        noise: SensorNoise | None = None,
        visual: bool = False,
    ) -> None:
        physics_dt = physics_dt or dt
        substeps = round(dt / physics_dt)
        if substeps < 1 or abs(substeps * physics_dt - dt) > 1e-9:
            raise SimulationError(
                f"control period dt={dt} s is not a multiple of physics_dt={physics_dt} s"
            )
        self.robot = robot
        self.dt = dt
        self.substeps = substeps
        self.mm: MujocoModel = build_mujoco(robot, world, physics_dt, visual=visual)
        self.model = self.mm.model
        self.data = mujoco.MjData(self.model)
        self._sensors = SensorReader(self.mm, noise)
        self._truth = GroundTruth(self.mm, self.data)
        self.n_joints = len(robot.joint_names)
        self.q_target = robot.q_nominal[7:].copy()
        self._settled: dict[bytes, np.ndarray] = {}
        self.reset()

    @property
    def time(self) -> float:
        """Simulation time [s]."""
        return float(self.data.time)

    @property
    def ground_truth(self) -> GroundTruth:
        """Simulator truth (contacts, object pose and mass): for evaluation only."""
        return self._truth

    def reset(self, q: np.ndarray | None = None, *, settle: bool = True) -> SensorReadings:
        """Put the robot at ``q`` (default the nominal posture, soles on the floor) at rest.

        The object and stands go to their configured poses; time restarts at 0.

        Args:
            q: configuration, shape (nq,), Pinocchio order.
            settle: start from rest at the static equilibrium instead of dropping into it:
                lower the robot into MuJoCo's soft contact layer (the fraction of a
                millimetre where the contacts carry its weight, by bisection on the base
                height), then let the joints sag under gravity against the PD (simulated
                before t = 0 with 10 times the joint damping, up to :data:`SETTLE_S`), and
                zero all velocities. The joints then sit a little off their targets
                (Talos knees about 0.02 rad), as they would on a real robot switched on
                in that posture. Only when the robot touches the ground at ``q``.

        Returns:
            The sensor readings of the initial state.
        """
        q = self.robot.q_nominal if q is None else np.asarray(q, dtype=float)
        if q.shape != (self.robot.model.nq,):
            raise SimulationError(f"q must have shape ({self.robot.model.nq},), got {q.shape}")
        mujoco.mj_resetData(self.model, self.data)  # object and stands at their model poses
        self.mm.qpos_from_pin(q, self.data.qpos)
        self.q_target = q[7:].copy()
        self.data.ctrl[:] = self.mm.ctrl(self.q_target)
        mujoco.mj_forward(self.model, self.data)
        if settle and self.data.ncon > 0:
            key = q.tobytes()
            if key in self._settled:  # deterministic: reuse the equilibrium found before
                self.data.qpos[:] = self._settled[key]
                mujoco.mj_forward(self.model, self.data)
            else:
                self._settle()
                self._sag()
                self._settled[key] = self.data.qpos.copy()
        self._sensors.reset()
        return self.read_sensors()

    def _settle(self, depth: float = 0.02, iterations: int = 40) -> None:
        """Bisect the base height offset in [-depth, 0] [m] until the contacts carry the weight."""
        z_index = self.mm.root_qpos + 2
        weight = self.mm.mass * -float(self.model.opt.gravity[2])
        z0 = float(self.data.qpos[z_index])
        low, high = -depth, 0.0
        for _ in range(iterations):
            mid = 0.5 * (low + high)
            self.data.qpos[z_index] = z0 + mid
            mujoco.mj_forward(self.model, self.data)
            if self._contact_fz() > weight:  # too deep
                low = mid
            else:
                high = mid
        self.data.qpos[z_index] = z0 + 0.5 * (low + high)
        mujoco.mj_forward(self.model, self.data)

    def _sag(self) -> None:
        """Simulate up to SETTLE_S with strong joint damping until at rest; time back to 0."""
        bias = self.model.actuator_biasprm
        kd = bias[:, 2].copy()
        bias[:, 2] = SETTLE_DAMPING * kd
        try:
            for _ in range(round(SETTLE_S / self.model.opt.timestep)):
                mujoco.mj_step(self.model, self.data)
                if np.abs(self.data.qvel).max() < 1e-4:
                    break
        finally:
            bias[:, 2] = kd
        self.data.qvel[:] = 0.0
        self.data.time = 0.0
        mujoco.mj_forward(self.model, self.data)

    def _contact_fz(self) -> float:
        """Total vertical force of the contacts on the robot [N]."""
        return sum(
            -float(c.force[2]) if c.body1 == 0 else float(c.force[2])  # force is on body1
            for c in self._truth.contacts()
            if 0 in (c.body1, c.body2)
        )

    def _check(self, name: str, value: np.ndarray | None) -> np.ndarray | None:
        return None if value is None else self._joint_vector(name, value)

    def _joint_vector(self, name: str, value: np.ndarray) -> np.ndarray:
        arr = np.asarray(value, dtype=float)
        if arr.shape != (self.n_joints,):
            raise SimulationError(f"{name} must have shape ({self.n_joints},), got {arr.shape}")
        if not np.all(np.isfinite(arr)):
            raise SimulationError(f"{name} is not finite: {arr}")
        return arr

    def step(
        self,
        q_target: np.ndarray,
        v_target: np.ndarray | None = None,
        tau_ff: np.ndarray | None = None,
        pd_scale: np.ndarray | None = None,
    ) -> None:
        """Advance one control period ``dt`` with joint targets held constant.

        Args:
            q_target: joint position targets [rad], shape (n,), Pinocchio order (``q[7:]``).
            v_target: joint velocity targets [rad/s], shape (n,), default zero.
            tau_ff: feed-forward joint torques [N m], shape (n,), default zero.
            pd_scale: per joint, the servo's gains scaled by this (0: the joint is a torque
                source, its feed-forward alone), shape (n,); None: the robot file's gains.

        Raises:
            SimulationError: wrong shapes, non-finite targets, or the simulation diverged.
        """
        q_t = self._joint_vector("q_target", q_target)
        self.q_target = q_t
        self.mm.set_pd_scale(self.model, pd_scale)
        self.data.ctrl[:] = self.mm.ctrl(
            q_t, self._check("v_target", v_target), self._check("tau_ff", tau_ff)
        )
        mujoco.mj_step(self.model, self.data, self.substeps)  # the substeps in one call
        if not np.all(np.isfinite(self.data.qpos)):
            raise SimulationError(f"simulation diverged at t = {self.time:.3f} s")

    def read_sensors(self) -> SensorReadings:
        """The sensor readings now (F/T and IMU values of the last physics step)."""
        return self._sensors.read(self.data)
