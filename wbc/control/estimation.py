"""What the controller estimates from its sensors each tick.

- hand wrenches: wrist F/T readings (world frame, applied to the robot), tared
  (the hands' own weight, measured before contact, removed) and low-passed;
- the squeeze force of each hand: the tared force along its palm normal;
- the vertical load of the object on the hands;
- the measured ZMP from the ankle sensors (and the support polygon);
- the object's mass and CoG, by :class:`wbc.models.identification.ObjectIdentifier`
  from the lift on (its lift-off detector excludes samples while the box rests).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from wbc.control.references import ramp
from wbc.models._common import GRAVITY as G
from wbc.models._common import lowpass_alpha
from wbc.models.identification import ObjectEstimate, ObjectIdentifier, WristSample
from wbc.models.lift_off import LiftOffDetector
from wbc.robot.model import Robot
from wbc.sim.sensors import SensorReadings
from wbc.sim.support import SupportMonitor

SIDES = ("left", "right")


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
        self._alpha_load = lowpass_alpha(0.5, dt)
        self.load_slow = 0.0  # [N] the load low-passed at 0.5 Hz, for compensation
        #: [s] the model goes from the measured load to the identified one over this time
        self.model_blend_s = 0.0
        self._identified_since: float | None = None

    def tare(self, readings: SensorReadings) -> None:
        """Add a pre-contact sample to the hands' tare (their own weight)."""
        self._tare_n += 1
        for s in SIDES:
            w = readings.wrenches[f"{s}_wrist_ft"]
            self._tare[s] += (np.r_[w.force, w.torque] - self._tare[s]) / self._tare_n
        self.tared = True
        self.identifier.tare(self._sample(readings, tared=False))

    def _sample(self, r: SensorReadings, tared: bool) -> WristSample:
        ws = [r.wrenches[f"{s}_wrist_ft"] for s in SIDES]
        return WristSample(
            p_hands=np.array([w.point for w in ws]),
            f_hands=np.array([w.force for w in ws]),
            tau_hands=np.array([w.torque for w in ws]),
            zmp=self.zmp[:2] if self.zmp is not None else None,
            com=self._com if self.zmp is not None else None,
        )

    def update(self, readings: SensorReadings, com: np.ndarray) -> None:
        """Process one tick of sensor readings; ``com`` is the robot CoM of the encoders [m]."""
        self.readings = readings
        self._com = com
        for s in SIDES:
            w = readings.wrenches[f"{s}_wrist_ft"]
            raw = np.r_[w.force, w.torque] - (self._tare[s] if self.tared else 0.0)
            h = self.hands[s]
            h.force = h.force + self.alpha * (raw[:3] - h.force)
            h.torque = h.torque + self.alpha * (raw[3:] - h.torque)
            h.point = w.point.copy()
        self.load_slow += self._alpha_load * (self.load - self.load_slow)
        self.zmp_margin, self.zmp = self.support.zmp_margin(readings)
        if self.identification and self.identifying and not self.frozen:
            self.estimate = self.identifier.update(self._sample(readings, tared=False))

    def squeeze_force(self, side: str, palm_normal: np.ndarray) -> float:
        """Inward force of one hand [N]: the box pushes the palm back along ``-palm_normal``."""
        return float(-self.hands[side].force @ palm_normal)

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

        Identified values once available; before, the measured load (low-passed, 0.5 Hz)
        at the hands' midpoint.
        """
        mid = self.sensor_midpoint
        est = self.estimate
        m_load = max(self.load_slow, 0.0) / G
        if self.identification and est is not None and est.lifted and np.isfinite(est.mass):
            com = mid.copy()
            com[:2] = mid[:2] + est.com_grasp[:2]
            now = self.readings.time if self.readings is not None else 0.0
            if self._identified_since is None:
                self._identified_since = now
            w = ramp(now, self._identified_since, self.model_blend_s)
            if w < 1.0:
                return m_load + w * (float(est.mass) - m_load), mid + w * (com - mid)
            return float(est.mass), com
        return m_load, mid
