"""Test bench: lift a box off a stand with welded hands and identify it from the sensors.

Sequence at the control period (1 kHz): the box rests on a stand between the hands
(welds off) -> tare the identifier on the free hands -> activate the welds -> the arms
lift the box (joint targets interpolated between two IK postures) -> hold -> a short tilt
of the held box about the line through both grasp points (the wrists rotate; not fed to the
identifier) -> hold.
Every tick feeds :class:`~wbc.models.ObjectIdentifier` what a controller could know:
wrist readings, wrist sensor orientations, the ankle-sensor ZMP and the robot CoM from
kinematics. The simulator truth (box mass, CoG) is only used to score the estimate.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from wbc.errors import SimulationError
from wbc.models import (
    HandModel,
    LiftOffDetector,
    ObjectEstimate,
    ObjectIdentifier,
    WristSample,
    cop_from_foot_wrenches,
)
from wbc.robot.model import Robot
from wbc.robot.world import ObjectConfig
from wbc.sim.sensors import SensorNoise, SensorReadings
from wbc.validation.dynamics import CentroidalSplit
from wbc.validation.held_box import ANKLES, ARM_JOINTS, HANDS, WRISTS, HeldBoxBench
from wbc.validation.posture import frame_poses, reach


@dataclass(frozen=True)
class LiftResult:
    """Identification outcome against the truth.

    Attributes:
        estimate: the identifier's final estimate.
        mass: true box mass [kg].
        com: true box CoG at the last sample [m], shape (3,).
        mass_error: relative mass error (estimate / truth - 1).
        com_error: CoG error estimate - truth [m], shape (3,).
        zmp_com_error: horizontal CoG error of the ZMP-based estimate [m], shape (2,).
        lift_off_time: time [s] from closing the welds to detecting lift-off (nan if never).
        left_stand: the box really left the stand (its bottom above the stand top) [bool].
    """

    estimate: ObjectEstimate
    mass: float
    com: np.ndarray
    mass_error: float
    com_error: np.ndarray
    zmp_com_error: np.ndarray
    lift_off_time: float
    left_stand: bool


def _smoothstep(u: float) -> float:
    u = min(max(u, 0.0), 1.0)
    return u * u * (3.0 - 2.0 * u)


def hand_models(
    robot: Robot, split: CentroidalSplit, q: np.ndarray, sensor_frames: list[str]
) -> list[HandModel]:
    """The grippers below the wrist sensors as :class:`HandModel`: mass, CoM in the sensor frame.

    From the robot model (pinocchio) at configuration ``q``, shape (nq,).
    """
    zero = np.zeros(robot.model.nv)
    _, _, below = split.compute(q, zero, zero)
    poses = frame_poses(robot, q, sensor_frames)
    return [
        HandModel(mass=b.mass, com=poses[f].actInv(b.com))
        for b, f in zip(below, sensor_frames, strict=True)
    ]


class LiftBench:
    """Talos lifting a welded box off a stand while identifying it.

    Args:
        box: the box (mass, size, CoG offset).
        noise: F/T sensor noise (e.g. ``SensorNoise(force_std=2, torque_std=0.2)``).
        lift: lift height of the hands [m].
        tilt_deg: tilt of the held box [deg] (0: none, the vertical CoG stays unobservable).
        detector: lift-off detector (default window 250 ticks, 2 N rise).
        use_hand_acceleration: give the identifier the grasp points' acceleration (from the
            encoders: kinematics with finite-differenced joint velocities) as the object's;
            else quasi-static. Lifting 12 kg excites the robot's ankle sway (~1.2 Hz).
        feed_during_tilt: also give the identifier the samples taken while the wrists turn
            (they bias the vertical CoG by up to 1 cm).
    """

    def __init__(
        self,
        box: ObjectConfig,
        noise: SensorNoise | None = None,
        lift: float = 0.08,
        tilt_deg: float = 20.0,
        detector: LiftOffDetector | None = None,
        use_hand_acceleration: bool = True,
        feed_during_tilt: bool = False,
    ) -> None:
        self.bench = HeldBoxBench("talos", box, stand=True, noise=noise)
        robot = self.bench.robot
        self.robot = robot
        self.sensor_frames = [self.bench.sim.mm.ft[r].frame for r in WRISTS]
        self.split = CentroidalSplit(robot, self.sensor_frames)
        self.identifier = ObjectIdentifier(
            robot_mass=robot.mass,
            lift_detector=detector or LiftOffDetector(window=250, rise_threshold=2.0),
            hand_models=hand_models(robot, self.split, self.bench.q_hold, self.sensor_frames),
        )
        hands = [robot.frame(h) for h in HANDS]
        q0 = self.bench.q_hold
        start = frame_poses(robot, q0, hands)
        up = {
            f: pin.SE3(T.rotation, T.translation + np.array([0, 0, lift])) for f, T in start.items()
        }
        self.q_lift = reach(robot, q0, up, ARM_JOINTS["talos"])
        axis = up[hands[0]].translation - up[hands[1]].translation
        R_tilt = pin.exp3(np.deg2rad(tilt_deg) * axis / np.linalg.norm(axis))
        tilted = {f: pin.SE3(R_tilt @ T.rotation, T.translation) for f, T in up.items()}
        self.q_tilt = reach(robot, self.q_lift, tilted, ARM_JOINTS["talos"])
        self.feet = [self.bench.sim.mm.ft[r].mass_below for r in ANKLES]
        self._data = robot.model.createData()
        self._hands = [robot.frame_id(robot.frame(h)) for h in HANDS]
        self._v_prev: np.ndarray | None = None
        self._lift_t, self._attach_t = float("nan"), 0.0
        self.use_hand_acceleration = use_hand_acceleration
        self.feed_during_tilt = feed_during_tilt

    def _sample(self, r: SensorReadings) -> WristSample:
        mm, d = self.bench.sim.mm, self.bench.sim.data
        w = [r.wrenches[x] for x in WRISTS]
        a = [r.wrenches[x] for x in ANKLES]
        zmp = cop_from_foot_wrenches(
            [x.point for x in a], [x.force for x in a], [x.torque for x in a],
            foot_masses=self.feet, foot_coms=[d.subtree_com[mm.ft[x].body_id] for x in ANKLES],
        )  # fmt: skip
        R_hands = np.array([d.site_xmat[mm.ft[x].site_id].reshape(3, 3) for x in WRISTS])
        return WristSample(
            object_acc=self._hand_acceleration(r),
            p_hands=[x.point for x in w],
            f_hands=[x.force for x in w],
            tau_hands=[x.torque for x in w],
            R_world_grasp=R_hands[0],  # the left wrist turns with the box
            zmp=zmp,
            com=pin.centerOfMass(self.robot.model, self._data, r.q),
            R_world_hands=R_hands,
        )

    def _hand_acceleration(self, r: SensorReadings) -> np.ndarray | None:
        """Mean classical acceleration of the grasp frames [m/s^2], shape (3,), from encoders."""
        v_prev, self._v_prev = self._v_prev, r.v.copy()
        if not self.use_hand_acceleration or v_prev is None:
            return None
        a = (r.v - v_prev) / self.bench.sim.dt
        model, data = self.robot.model, self._data
        pin.forwardKinematics(model, data, r.q, r.v, a)
        acc = [
            pin.getFrameClassicalAcceleration(model, data, f, pin.LOCAL_WORLD_ALIGNED).linear
            for f in self._hands
        ]
        return np.mean(acc, axis=0)

    def _move(
        self,
        q_from: np.ndarray,
        q_to: np.ndarray,
        duration: float,
        feed: bool,
        linear: bool = False,
    ) -> None:
        """Joint targets from q_from to q_to over ``duration`` [s] (smoothstep, or ``linear``)."""
        sim = self.bench.sim
        n = round(duration / sim.dt)
        for k in range(n):
            s = (k + 1) / n if linear else _smoothstep((k + 1) / n)
            sim.step((1 - s) * q_from[7:] + s * q_to[7:])
            r = sim.read_sensors()
            if feed:
                self.identifier.push(self._sample(r))
                if self.identifier.detector.lifted and np.isnan(self._lift_t):
                    self._lift_t = sim.time - self._attach_t

    def run(self) -> LiftResult:
        """Tare, grasp, lift, hold, tilt, hold; the estimate against the truth."""
        bench, sim = self.bench, self.bench.sim
        q0 = bench.q_hold
        self._lift_t, self._attach_t = float("nan"), 0.0
        self._move(q0, q0, 0.2, feed=False)  # the box settles on the stand
        for _ in range(200):
            sim.step(q0[7:])
            self.identifier.tare(self._sample(sim.read_sensors()))
        bench.attach()
        self._attach_t = sim.time
        self._move(q0, q0, 0.1, feed=True)
        # constant speed: the load rises steadily while the stand still carries the box
        self._move(q0, self.q_lift, 1.0, feed=True, linear=True)
        self._move(self.q_lift, self.q_lift, 0.5, feed=True)
        stand_top = bench.stand_top
        truth = sim.ground_truth
        pose = truth.object_pose()
        if pose is None or bench.box is None or stand_top is None:
            raise SimulationError("the lift bench needs a box on a stand")
        left = bool(pose[0][2] - 0.5 * bench.box.size[2] > stand_top + 0.01)
        # the wrists' rotation is not quasi-static (the box's angular acceleration and the
        # CoG's acceleration beyond the grasp points' are not modelled): identify at rest only
        self._move(self.q_lift, self.q_tilt, 0.7, feed=self.feed_during_tilt)
        self._move(self.q_tilt, self.q_tilt, 0.8, feed=True)
        est = self.identifier.estimate
        com = truth.object_com()
        if com is None:
            raise SimulationError("the lift bench needs a box")
        mass = bench.box.mass
        return LiftResult(
            estimate=est,
            mass=mass,
            com=com,
            mass_error=est.mass / mass - 1.0,
            com_error=est.com - com,
            zmp_com_error=est.com_from_zmp - com[:2],
            lift_off_time=self._lift_t,
            left_stand=left,
        )
