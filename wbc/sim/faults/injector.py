"""Sensor faults: latency, noise, bias, dropout and NaN/Inf readings on the F/T sensors.

The one sensor-fault model of a run (the ``faults.ft`` section): the runner
(:mod:`wbc.control.runner`) applies it between the simulator and the controller and logs
what it delivered (``sensed_f_<sensor>``); the simulator's own readings are exact.

:class:`FaultInjector` sits between the simulator's sensors and the controller:
``readings = injector.apply(reader.read(data), t)``. It is seeded, so a run
with faults is reproducible.
"""

from __future__ import annotations

import dataclasses
from collections import Counter, deque

import numpy as np

from wbc.sim.faults.config import FTFaultConfig
from wbc.sim.sensors import SensorReadings, Wrench


class FaultInjector:
    """Corrupts the F/T readings of :class:`SensorReadings` as a :class:`FTFaultConfig` says.

    Per tick and sensor, in this order: the reading ``latency`` seconds old is taken, then
    a dropout (the reading is lost: the previous delivered reading repeats, or NaN), else
    a NaN or an Inf reading, else that reading plus bias plus white noise.

    Args:
        config: the faults.
        seed: random seed.

    Attributes:
        counts: faults injected so far, by kind (``dropout``, ``nan``, ``inf``).
    """

    def __init__(self, config: FTFaultConfig, seed: int = 0) -> None:
        self.config = config
        self.seed = seed
        self.reset()

    def reset(self) -> None:
        self._rng = np.random.default_rng(self.seed)
        self._last: dict[str, Wrench] = {}
        self._history: deque[tuple[float, dict[str, Wrench]]] = deque()
        self.counts: Counter[str] = Counter()

    def _delayed(self, readings: SensorReadings, t: float) -> dict[str, Wrench]:
        """The wrenches of the newest readings at least ``latency`` old (the oldest kept
        before any is)."""
        self._history.append((t, dict(readings.wrenches)))
        latency = self.config.latency
        while len(self._history) > 1 and self._history[1][0] <= t - latency + 1e-9:
            self._history.popleft()
        return dict(self._history[0][1])

    def _in_window(self, t: float) -> bool:
        c = self.config
        return t >= c.start and (c.end is None or t <= c.end)

    def _corrupt(self, role: str, w: Wrench) -> Wrench:
        c, rng = self.config, self._rng
        # Draw every random number each tick so that the stream does not depend on
        # which branch was taken (changing one probability keeps the others' draws).
        u_drop, u_nan, u_inf = rng.random(3)
        noise_f = rng.normal(0.0, 1.0, 3) * c.force_std
        noise_t = rng.normal(0.0, 1.0, 3) * c.torque_std
        sign = 1.0 if rng.random() < 0.5 else -1.0
        if u_drop < c.dropout:
            self.counts["dropout"] += 1
            if c.dropout_mode == "hold" and role in self._last:
                return self._last[role]
            return Wrench(np.full(3, np.nan), np.full(3, np.nan), w.point)
        if u_nan < c.nan_probability:
            self.counts["nan"] += 1
            return Wrench(np.full(3, np.nan), np.full(3, np.nan), w.point)
        if u_inf < c.inf_probability:
            self.counts["inf"] += 1
            return Wrench(np.full(3, sign * np.inf), np.full(3, sign * np.inf), w.point)
        return Wrench(
            force=w.force + np.asarray(c.force_bias) + noise_f,
            torque=w.torque + np.asarray(c.torque_bias) + noise_t,
            point=w.point,
        )

    def apply(self, readings: SensorReadings, t: float) -> SensorReadings:
        """The readings the controller receives at time ``t`` [s] (the input is not modified)."""
        if not self.config.active or not self._in_window(t):
            return readings
        wrenches = dict(readings.wrenches)
        if self.config.latency:
            delayed = self._delayed(readings, t)
            wrenches.update({r: delayed[r] for r in self.config.sensors if r in delayed})
        for role in self.config.sensors:
            if role not in wrenches:
                continue
            delivered = self._corrupt(role, wrenches[role])
            if np.all(np.isfinite(delivered.force)) and np.all(np.isfinite(delivered.torque)):
                self._last[role] = delivered
            wrenches[role] = delivered
        return dataclasses.replace(readings, wrenches=wrenches)
