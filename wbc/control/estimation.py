"""What the controller estimates from its sensors each tick.

- hand wrenches: wrist F/T readings (world frame, applied to the robot), tared
  (the hands' own weight, measured before contact, removed) and low-passed;
- the squeeze force of each hand: the tared force along its palm normal;
- the vertical load of the object on the hands;
- the measured ZMP from the ankle sensors (and the support polygon);
- the object's mass and CoG, by :class:`wbc.models.identification.ObjectIdentifier`
  from the lift on (its lift-off detector excludes samples while the box rests), in the
  **grasp frame**: origin the midpoint of the two grasp points, axes fixed to the hands
  (x forward, y from the right grasp point to the left, z up at the first sample), all from
  the encoders and the base pose; the hands' own weight (the grippers below the wrist
  sensors, from the robot model) removed at their current orientation, so that a tilt of
  the held box (the hold's ``tilt`` target) makes the vertical CoG observable.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from wbc.control.references import ramp
from wbc.models._common import GRAVITY as G
from wbc.models._common import cross3, lowpass_alpha
from wbc.models.identification import HandModel, ObjectEstimate, ObjectIdentifier, WristSample
from wbc.models.lift_off import LiftOffDetector
from wbc.robot.model import Robot
from wbc.sim.sensors import SensorReadings
from wbc.sim.support import SupportMonitor

SIDES = ("left", "right")


def _below(model: pin.Model, frame: int, stop: set[int]) -> bool:
    """Whether the parent-frame chain of ``frame`` reaches one of ``stop``."""
    while frame != 0:
        if frame in stop:
            return True
        frame = model.frames[frame].parentFrame
    return False


def hand_model(robot: Robot, sensor_frame: str, q: np.ndarray) -> HandModel:
    """What hangs below one wrist sensor (the gripper), from the robot model at ``q``, shape
    (nq,): its mass [kg] and CoM [m] in the sensor frame.

    The links fused into the sensor's joint beyond the sensor carry their inertia on their
    fixed-joint frames (pinocchio 3); the moving joints beyond it (the gripper's) count whole.
    """
    model = robot.model
    sensor = robot.frame_id(sensor_frame)
    f_s = model.frames[sensor]
    data = model.createData()
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    pieces: list[tuple[float, np.ndarray]] = []  # (mass [kg], CoM in the world [m])
    if model.frames[f_s.parentFrame].type == pin.FrameType.JOINT:
        stop = {sensor}
        inertia = model.inertias[f_s.parentJoint]
        pieces.append((inertia.mass, data.oMi[f_s.parentJoint].act(inertia.lever)))
    else:
        stop = {sensor, f_s.parentFrame}
        for fid, fr in enumerate(model.frames):
            if (fr.type == pin.FrameType.FIXED_JOINT and fr.parentJoint == f_s.parentJoint
                    and _below(model, fid, stop)):  # fmt: skip
                inertia = fr.placement.act(fr.inertia)
                pieces.append((inertia.mass, data.oMi[fr.parentJoint].act(inertia.lever)))
    for j in range(1, model.njoints):
        if j != f_s.parentJoint and _below(
            model, model.getFrameId(model.names[j], pin.FrameType.JOINT), stop
        ):
            inertia = model.inertias[j]
            pieces.append((inertia.mass, data.oMi[j].act(inertia.lever)))
    mass = float(sum(m for m, _ in pieces))
    if mass <= 0.0:
        return HandModel(0.0)
    com = sum(m * c for m, c in pieces) / mass
    return HandModel(mass, data.oMf[sensor].actInv(com))


def _grasp_axes(p_left: np.ndarray, p_right: np.ndarray) -> np.ndarray:
    """Grasp-frame axes [x y z], shape (3, 3): y from the right grasp point to the left,
    x horizontal and perpendicular to it (forward), z = x cross y."""
    y = p_left - p_right
    y /= np.linalg.norm(y)
    x = cross3(y, (0.0, 0.0, 1.0))
    x /= np.linalg.norm(x)
    return np.column_stack([x, y, cross3(x, y)])


@dataclass
class HandState:
    """Filtered, tared wrench of one hand, world frame, applied to the robot."""

    force: np.ndarray = field(default_factory=lambda: np.zeros(3))  # [N]
    torque: np.ndarray = field(default_factory=lambda: np.zeros(3))  # [N m]
    point: np.ndarray = field(default_factory=lambda: np.zeros(3))  # sensor point [m]


class Estimator:
    """Filters, tare, ZMP and identification.

    Args:
        robot: the robot (mass, soles).
        dt: control period [s].
        cutoff_hz: low-pass cut-off of the wrist wrenches [Hz].
        identification: run the object identification.
    """

    def __init__(self, robot: Robot, dt: float, cutoff_hz: float, identification: bool) -> None:
        self.robot = robot
        self.alpha = lowpass_alpha(cutoff_hz, dt)
        self.identification = identification
        self.support = SupportMonitor(robot)
        self.identifier = ObjectIdentifier(
            robot_mass=robot.mass,
            lift_detector=LiftOffDetector(window=40, rise_threshold=3.0, min_load=8.0),
            # 1 s memory at 200 Hz: the lift-off detector can fire on a plateau of a box
            # still partly on its stand (the arms take its weight slowly); later samples,
            # with the box hanging in the hands, then outweigh those.
            forgetting=float(np.exp(-dt / 1.0)),
        )
        self.hands = {s: HandState() for s in SIDES}
        self._tare = {s: np.zeros(6) for s in SIDES}
        self._tare_n = 0
        self.tared = False
        self.identifying = False
        #: estimate frozen (e.g. while walking): identifying stays on for the compensation
        self.frozen = False
        self.estimate: ObjectEstimate | None = None
        self.zmp: np.ndarray | None = None
        self.zmp_margin = float("nan")
        self.readings: SensorReadings | None = None
        self._frames = {
            s: (robot.frame_id(robot.frame(f"{s}_hand")),
                robot.frame_id(robot.frame(f"{s}_wrist_ft"))) for s in SIDES
        }  # fmt: skip
        #: each hand's rotation to the grasp frame, fixed at the first identification sample
        self._hand_grasp: dict[str, np.ndarray] | None = None
        #: grasp frame (origin [m], shape (3,); rotation, shape (3, 3)) this tick, encoders
        self.grasp_pose: tuple[np.ndarray, np.ndarray] | None = None
        self._R_sensors = np.tile(np.eye(3), (2, 1, 1))
        #: from :meth:`restart_identification` on, the mass [kg] and grasp-frame CoG [m],
        #: shape (3,), the controller is served: low-passed towards the estimate
        self._served: tuple[float, np.ndarray] | None = None
        self._alpha_served = lowpass_alpha(self.SERVED_CUTOFF_HZ, dt)
        self._alpha_load = lowpass_alpha(0.5, dt)
        self.load_slow = 0.0  # [N] the load low-passed at 0.5 Hz, for compensation
        #: [s] the model goes from the measured load to the identified one over this time
        self.model_blend_s = 0.0
        self._identified_since: float | None = None

    #: samples of a restarted identification before the controller's model follows it
    RESTART_SAMPLES = 40
    #: [Hz] from a restart on, the controller's model follows the estimate through this
    #: low-pass: the estimate jumps when the restarted identifier takes over and when the
    #: samples resume after the tilt turned the box (20 kg: its CoG by 3 cm, the CoM target
    #: by 2 mm in a tick, the ZMP margin fell from 9.7 to 3.0 cm for a tick)
    SERVED_CUTOFF_HZ = 0.5

    def tare(self, readings: SensorReadings) -> None:
        """Add a pre-contact sample to the hands' tare (their own weight)."""
        self._tare_n += 1
        for s in SIDES:
            w = readings.wrenches[f"{s}_wrist_ft"]
            self._tare[s] += (np.r_[w.force, w.torque] - self._tare[s]) / self._tare_n
        self.tared = True
        if self.identifier.hand_models is None:  # the grippers' weight, from the robot model
            self.identifier.hand_models = [
                hand_model(self.robot, self.robot.frame(f"{s}_wrist_ft"), readings.q) for s in SIDES
            ]
        self._kinematics(readings)
        self.identifier.tare(self._sample(readings))
        self._hand_grasp = None  # the grasp frame is fixed at the first identification sample

    def restart_identification(self) -> None:
        """Identify from here on only (a still hold after the lift's transient), without
        forgetting; the controller's model goes from the previous estimate to the new one
        through a low-pass (:attr:`SERVED_CUTOFF_HZ`, from :attr:`RESTART_SAMPLES` on)."""
        est = self.estimate
        if not self.identification or not self.lifted or est is None or not np.isfinite(est.mass):
            return
        self._served = (float(est.mass), est.com_grasp.copy())
        self.identifier.restart(forgetting=1.0)

    def _kinematics(self, r: SensorReadings) -> None:
        """Wrist sensor orientations and the grasp frame from the encoders and base pose (the
        support monitor's placements at ``r.q``: the controller's, shared, on its ticks)."""
        oMf = self.support.placements(r.q).oMf
        hands = {}
        for k, s in enumerate(SIDES):
            hand, sensor = self._frames[s]
            hands[s] = oMf[hand]
            self._R_sensors[k] = oMf[sensor].rotation
        o = 0.5 * (hands["left"].translation + hands["right"].translation)
        if self._hand_grasp is None:
            axes = _grasp_axes(hands["left"].translation, hands["right"].translation)
            self._hand_grasp = {s: hands[s].rotation.T @ axes for s in SIDES}
        # the mean of both hands' view of the grasp frame, back onto a rotation
        u, _, vt = np.linalg.svd(sum(hands[s].rotation.dot(self._hand_grasp[s]) for s in SIDES))
        self.grasp_pose = (o, u.dot(np.diag([1.0, 1.0, np.linalg.det(u.dot(vt))])).dot(vt))

    def _sample(self, r: SensorReadings) -> WristSample:
        ws = [r.wrenches[f"{s}_wrist_ft"] for s in SIDES]
        o, R = self.grasp_pose if self.grasp_pose is not None else (None, None)
        return WristSample(
            p_hands=np.array([w.point for w in ws]),
            f_hands=np.array([w.force for w in ws]),
            tau_hands=np.array([w.torque for w in ws]),
            R_world_grasp=R,
            p_grasp=o,
            zmp=self.zmp[:2] if self.zmp is not None else None,
            com=self._com if self.zmp is not None else None,
            R_world_hands=self._R_sensors.copy(),
        )

    def update(
        self, readings: SensorReadings, com: np.ndarray, kinematics: pin.Data | None = None
    ) -> None:
        """Process one tick of sensor readings; ``com`` is the robot CoM of the encoders [m];
        ``kinematics``, if given, holds the joint and frame placements at ``readings.q``
        (``framesForwardKinematics``, unchanged until the next update): read, not redone."""
        self.readings = readings
        self._com = com
        if kinematics is not None:
            self.support.share_kinematics(kinematics, readings.q)
        for s in SIDES:
            w = readings.wrenches[f"{s}_wrist_ft"]
            raw = np.concatenate((w.force, w.torque)) - (self._tare[s] if self.tared else 0.0)
            h = self.hands[s]
            h.force = h.force + self.alpha * (raw[:3] - h.force)
            h.torque = h.torque + self.alpha * (raw[3:] - h.torque)
            h.point = w.point.copy()
        self.load_slow += self._alpha_load * (self.load - self.load_slow)
        self.zmp_margin, self.zmp = self.support.zmp_margin(readings)
        if self.identification and self.identifying:
            self._kinematics(readings)
            if not self.frozen:
                self.estimate = self.identifier.update(self._sample(readings))
            est = self.estimate
            if (self._served is not None and est is not None and np.isfinite(est.mass)
                    and est.n_samples >= self.RESTART_SAMPLES):  # fmt: skip
                m, c = self._served
                a = self._alpha_served
                self._served = (m + a * (float(est.mass) - m), c + a * (est.com_grasp - c))

    def squeeze_force(self, side: str, palm_normal: np.ndarray) -> float:
        """Inward force of one hand [N]: the box pushes the palm back along ``-palm_normal``."""
        return float((-self.hands[side].force).dot(palm_normal))

    @property
    def load(self) -> float:
        """Vertical load of the object on both hands [N] (positive pulling down)."""
        return float(-(self.hands["left"].force[2] + self.hands["right"].force[2]))

    @property
    def lifted(self) -> bool:
        return bool(self.identifier.detector.lifted)

    @property
    def sensor_midpoint(self) -> np.ndarray:
        """Midpoint of the two wrist sensor points [m], shape (3,)."""
        return 0.5 * (self.hands["left"].point + self.hands["right"].point)

    def object_model(self) -> tuple[float, np.ndarray]:
        """Mass [kg] and CoG [m] of the held object the controller believes in.

        Identified values once available, the CoG carried by the grasp frame as it is now
        (its height the grasp point's while the vertical CoG is not observable); before,
        the measured load (low-passed, 0.5 Hz) at the wrist sensors' midpoint.
        """
        mid = self.sensor_midpoint
        est = self.estimate
        m_load = max(self.load_slow, 0.0) / G
        if (self.identification and est is not None and est.lifted and np.isfinite(est.mass)
                and self.grasp_pose is not None):  # fmt: skip
            o, R = self.grasp_pose
            mass, c = (float(est.mass), est.com_grasp) if self._served is None else self._served
            com = o + R.dot(c)
            if not est.vertical_observable:
                com[2] = o[2]
            now = self.readings.time if self.readings is not None else 0.0
            if self._identified_since is None:
                self._identified_since = now
            w = ramp(now, self._identified_since, self.model_blend_s)
            if w < 1.0:
                return m_load + w * (mass - m_load), mid + w * (com - mid)
            return mass, com
        return m_load, mid
