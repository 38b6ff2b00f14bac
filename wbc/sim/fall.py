"""Fall detection: the pelvis dropped too low or tilted too far."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydantic import Field

from wbc.config.loader import StrictModel
from wbc.models._common import clamp


class FallConfig(StrictModel):
    """When a robot counts as fallen.

    Attributes:
        min_height_ratio: fallen when the pelvis is below this fraction of its nominal
            height (a deep squat stays well above 0.5).
        max_tilt: fallen when the pelvis z axis is more than this far from vertical [rad].
    """

    min_height_ratio: float = Field(default=0.5, gt=0.0, lt=1.0)
    max_tilt: float = Field(default=0.8, gt=0.0, le=np.pi)


@dataclass
class FallDetector:
    """Latches ``fell`` once the pelvis pose leaves the allowed region.

    Args:
        nominal_height: pelvis height of the nominal posture [m].
        config: thresholds.
        tilt_body: the body whose rotation :meth:`update` is given, named in the reason.
    """

    nominal_height: float
    config: FallConfig
    tilt_body: str = "pelvis"
    fell: bool = False
    reason: str | None = None
    time: float | None = None

    def update(self, time: float, position: np.ndarray, rotation: np.ndarray) -> bool:
        """Check the pelvis position [m], shape (3,), and the rotation, shape (3, 3), of
        ``tilt_body``; returns fell."""
        if self.fell:
            return True
        tilt = float(np.arccos(clamp(rotation[2, 2], -1.0, 1.0)))
        if position[2] < self.config.min_height_ratio * self.nominal_height:
            self.fell, self.reason = True, f"pelvis height {position[2]:.3f} m"
        elif tilt > self.config.max_tilt:
            self.fell, self.reason = True, f"{self.tilt_body} tilt {tilt:.2f} rad"
        if self.fell:
            self.time = time
        return self.fell
