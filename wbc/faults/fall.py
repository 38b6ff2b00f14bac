"""Fall detection from the controller's own state: pelvis height and trunk tilt.

A fall is declared the first time the pelvis drops below ``min_height_ratio`` of
its initial height or the pelvis tilts more than ``max_tilt_deg`` from the
vertical; the event keeps the time and the phase, for ``metrics.json``.
The height threshold is a ratio because a squat lowers the pelvis on purpose
(the paper's grasp needs a CoM drop of 15 cm and more).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated

import numpy as np
from pydantic import Field

from wbc.config.loader import StrictModel


class FallDetectorConfig(StrictModel):
    """Attributes:
    min_height_ratio: pelvis height / initial pelvis height below which the robot fell.
    max_tilt_deg: pelvis tilt from the vertical above which the robot fell [deg].
    """

    min_height_ratio: Annotated[float, Field(gt=0.0, lt=1.0)] = 0.5
    max_tilt_deg: Annotated[float, Field(gt=0.0, le=180.0)] = 45.0


@dataclass(frozen=True)
class FallEvent:
    """When and how the robot fell: time [s], phase, reason, pelvis height [m], tilt [deg]."""

    time: float
    phase: str
    reason: str
    pelvis_height: float
    tilt_deg: float

    def as_dict(self) -> dict[str, object]:
        return {
            "time_s": self.time,
            "phase": self.phase,
            "reason": self.reason,
            "pelvis_height_m": self.pelvis_height,
            "tilt_deg": self.tilt_deg,
        }


def tilt_deg(quat_xyzw: np.ndarray) -> float:
    """Angle between the body z axis and the world z axis [deg], from a unit quaternion xyzw."""
    x, y, _, _ = (float(c) for c in quat_xyzw)
    # World z-component of the body z axis: R[2, 2] = 1 - 2 (x^2 + y^2).
    cos_tilt = 1.0 - 2.0 * (x * x + y * y)
    return math.degrees(math.acos(max(-1.0, min(1.0, cos_tilt))))


class FallDetector:
    """Watches the pelvis pose (free-flyer part of ``q``) every tick.

    Args:
        config: thresholds.
        initial_height: pelvis height when standing [m]; None: the first height seen.
    """

    def __init__(
        self, config: FallDetectorConfig | None = None, initial_height: float | None = None
    ):
        self.config = config or FallDetectorConfig()
        self.initial_height = initial_height
        self.event: FallEvent | None = None

    @property
    def fell(self) -> bool:
        return self.event is not None

    def update(self, q: np.ndarray, t: float, phase: str) -> FallEvent | None:
        """Check one configuration (Pinocchio order: base position, quaternion xyzw, joints).

        Returns:
            The fall event, from the tick it is first detected on (then always the same).
        """
        if self.event is not None:
            return self.event
        height = float(q[2])
        if self.initial_height is None:
            self.initial_height = height
        tilt = tilt_deg(q[3:7])
        reason = None
        if not (math.isfinite(height) and math.isfinite(tilt)):
            reason = "non-finite pelvis pose"
        elif height < self.config.min_height_ratio * self.initial_height:
            reason = f"pelvis height {height:.3f} m < {self.config.min_height_ratio:g} x initial"
        elif tilt > self.config.max_tilt_deg:
            reason = f"pelvis tilt {tilt:.1f} deg > {self.config.max_tilt_deg:g} deg"
        if reason is not None:
            self.event = FallEvent(t, phase, reason, height, tilt)
        return self.event
