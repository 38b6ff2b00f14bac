"""Lift-off detection: the object has left its support once the wrist load stops rising."""

from __future__ import annotations

from collections import deque

import numpy as np

from wbc.models._common import ModelError


class LiftOffDetector:
    """Plateau detector on the vertical wrist load.

    While the hands take the object's weight from its support the vertical
    load rises; once the object hangs from the hands it stays at ``m_o g``.
    The detector fits a line to the last ``window`` samples and reports
    lift-off (latched) when the load over the window rose by less than
    ``rise_threshold`` and its mean exceeds ``min_load``. A line fit rather than
    max - min keeps sensor noise from masking the plateau.

    Args:
        window: samples in the fitting window (>= 3).
        rise_threshold: largest rise over the window [N] that counts as a plateau.
        min_load: smallest mean load [N] that counts as holding something.
    """

    def __init__(
        self, window: int = 50, rise_threshold: float = 2.0, min_load: float = 5.0
    ) -> None:
        if window < 3:
            raise ModelError(f"window must be >= 3 samples, got {window}")
        self.window = window
        self.rise_threshold = rise_threshold
        self.min_load = min_load
        centred = np.arange(window) - (window - 1) / 2.0
        self._slope_weights = centred / np.dot(centred, centred)
        self._loads: deque[float] = deque(maxlen=window)
        self.lifted = False
        self.rise = float("nan")
        #: False: no lift-off latched (e.g. the hands have not risen yet)
        self.gate = True

    def reset(self) -> None:
        """Forget the history and the latched state."""
        self._loads.clear()
        self.lifted = False
        self.rise = float("nan")

    def update(self, load: float) -> bool:
        """Add one vertical load sample [N] (positive = the object pulls the hands down).

        Returns:
            True from the sample at which lift-off is detected on.
        """
        self._loads.append(float(load))
        if self.lifted or len(self._loads) < self.window:
            return self.lifted
        values = np.fromiter(self._loads, dtype=float, count=self.window)
        self.rise = float(self._slope_weights @ values) * (self.window - 1)
        if self.gate and values.mean() > self.min_load and self.rise < self.rise_threshold:
            self.lifted = True
        return self.lifted
