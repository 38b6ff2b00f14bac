"""Small signal filters of the controller."""

from __future__ import annotations

from dataclasses import dataclass

from wbc.control.references import ramp
from wbc.models._common import lowpass_alpha


class FallingLowPass:
    """A first-order low-pass that never rises: ``y += alpha * min(x - y, 0)``.

    For a load handed over to a support (the box being set down): the hands' share only
    falls, and the filter keeps measurement noise and the arms' own shaking out of the
    compensation that follows it.

    Args:
        cutoff_hz: cutoff frequency [Hz]; <= 0 follows every fall at once.
        dt: sampling period [s].
        value: the starting value (the unit of the input).
    """

    def __init__(self, cutoff_hz: float, dt: float, value: float) -> None:
        self.alpha = lowpass_alpha(cutoff_hz, dt)
        self.value = float(value)

    def update(self, x: float) -> float:
        """One sample in, the filtered value out."""
        self.value += self.alpha * min(float(x) - self.value, 0.0)
        return self.value


@dataclass
class Unload:
    """The hand-over of a set-down box to its support, from the touch-down on.

    The hands' vertical load (as the feed-forward and the arms' impedance assume it) is
    ramped from its value at the touch-down to 0 over ``duration``; the box's compensation
    keeps its mass until the hands have let go, then fades out over ``fade_s`` from
    :meth:`fade_out`.

    Past the touch-down the stretched arms are struts between the stiff legs and a box
    resting on its stand: whatever load the controller assumes they carry, they press or
    lift. Following the measured load instead, the body settled on the box, and moving the
    CoM target forward while the hands still held it pushed the robot back onto its heels.

    Args:
        start: time of the touch-down [s].
        mass: the mass the compensation held then [kg].
        load: the hands' vertical load then [N] (both hands, positive pulling down).
        duration: of the load's ramp to 0 [s].
    """

    start: float
    mass: float
    load: float
    duration: float
    fade_start: float | None = None  # [s] the compensation's fade-out began
    fade_s: float = 2.0  # [s]

    def hand_load(self, now: float) -> float:
        """The load the hands carry at ``now`` [N] (both hands)."""
        return self.load * (1.0 - ramp(now, self.start, self.duration))

    def fade_out(self, now: float, duration: float) -> None:
        """Fade the compensation out from ``now`` [s] over ``duration`` [s]."""
        self.fade_start, self.fade_s = now, duration

    def compensated_mass(self, now: float) -> float:
        """The mass the compensation keeps at ``now`` [kg]."""
        if self.fade_start is None:
            return self.mass
        return self.mass * (1.0 - ramp(now, self.fade_start, self.fade_s))
