"""The controller's first line of defence: reject non-finite or absurd sensor readings.

A rejected reading is replaced by the last good one of the same sensor (a
zero-order hold), and counted; the controller never sees a NaN.
"""

from __future__ import annotations

import dataclasses
import math
from collections import Counter
from typing import Annotated

import numpy as np
from pydantic import Field

from wbc.config.loader import StrictModel
from wbc.errors import SimulationError
from wbc.sim.sensors import SensorReadings, Wrench


class SensorGuardConfig(StrictModel):
    """Limits beyond which a reading is not believed.

    Attributes:
        enabled: False passes every reading through.
        max_force: largest believable force norm of one F/T sensor [N].
        max_torque: largest believable torque norm of one F/T sensor [N m].
        max_consecutive: rejections in a row of one sensor after which the run stops
            with a :class:`SimulationError` (None: hold the last good value forever).
    """

    enabled: bool = True
    max_force: Annotated[float, Field(gt=0.0)] = 5000.0
    max_torque: Annotated[float, Field(gt=0.0)] = 1000.0
    max_consecutive: Annotated[int, Field(ge=1)] | None = None


def _finite(*arrays: np.ndarray) -> bool:
    """Every entry finite (a sum of finite numbers is finite unless it overflows, which a
    sensor reading never does; NaN and Inf propagate into it): one reduction per array."""
    for a in arrays:
        total = float(a.sum())
        if total != total or total in (math.inf, -math.inf):
            return False
    return True


class SensorGuard:
    """Rejects bad readings and holds the last good value.

    Args:
        config: the limits.

    Attributes:
        rejections: rejected readings so far, by sensor (``left_wrist_ft``, ..., ``q``, ``v``,
            ``imu``).
        consecutive: current run of rejections, by sensor.
    """

    def __init__(self, config: SensorGuardConfig | None = None) -> None:
        self.config = config or SensorGuardConfig()
        self.reset()

    def reset(self) -> None:
        self.rejections: Counter[str] = Counter()
        self.consecutive: Counter[str] = Counter()
        self._good_wrench: dict[str, Wrench] = {}
        self._good_state: SensorReadings | None = None

    @property
    def total_rejections(self) -> int:
        return sum(self.rejections.values())

    def _reject(self, name: str, t: float) -> None:
        self.rejections[name] += 1
        self.consecutive[name] += 1
        limit = self.config.max_consecutive
        if limit is not None and self.consecutive[name] >= limit:
            n_bad = self.consecutive[name]
            raise SimulationError(
                f"sensor '{name}' gave {n_bad} bad readings in a row (t={t:.3f} s)"
            )

    def wrench_ok(self, w: Wrench) -> bool:
        """Finite, and force and torque norms within the limits."""
        if not _finite(w.point):
            return False
        # a NaN or an infinite entry makes its norm NaN or inf, which fails the limit: the
        # norms check finiteness too (np.linalg.norm of a vector is this sqrt of its dot)
        c, f, tau = self.config, w.force, w.torque
        return math.sqrt(f.dot(f)) <= c.max_force and math.sqrt(tau.dot(tau)) <= c.max_torque

    def filter(self, readings: SensorReadings) -> SensorReadings:
        """Readings with every bad value replaced by the last good one.

        A bad F/T reading with no good one before it becomes a zero wrench at the sensor
        point (the sensor is then treated as unloaded until it reads again).
        """
        if not self.config.enabled:
            return readings
        t = readings.time
        wrenches: dict[str, Wrench] | None = None  # a copy, once a reading is replaced
        for role, w in readings.wrenches.items():
            if self.wrench_ok(w):
                self._good_wrench[role] = w
                self.consecutive[role] = 0
                continue
            self._reject(role, t)
            held = self._good_wrench.get(role)
            if held is None:
                point = w.point if _finite(w.point) else np.zeros(3)
                held = Wrench(np.zeros(3), np.zeros(3), point)
            if wrenches is None:
                wrenches = dict(readings.wrenches)
            wrenches[role] = held
        changes: dict[str, object] = {} if wrenches is None else {"wrenches": wrenches}
        good = self._good_state
        state_finite = True  # q and v of the output (a held value was finite when kept)
        for name in ("q", "v"):
            if _finite(getattr(readings, name)):
                self.consecutive[name] = 0
            elif good is not None:
                self._reject(name, t)
                changes[name] = getattr(good, name)
            else:
                self._reject(name, t)
                state_finite = False
        imu = readings.imu
        if imu is not None and not _finite(imu.gyro, imu.accel, imu.quat):
            self._reject("imu", t)
            changes["imu"] = good.imu if good is not None else None
        # nothing replaced: the readings themselves (they are never modified)
        out = dataclasses.replace(readings, **changes) if changes else readings  # type: ignore[arg-type]
        if state_finite:
            self._good_state = out
        return out
