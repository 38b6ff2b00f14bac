"""The joint command: what a controller sends to the simulation, one per control tick."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class JointCommand:
    """Joint targets of one tick, Pinocchio joint order.

    Attributes:
        q_target: joint position targets [rad], shape (n,).
        tau_ff: feed-forward torques [N m], shape (n,) (None: none).
        v_target: joint velocity targets [rad/s], shape (n,) (None: zero).
        solve_time_s: wall time the controller spent computing it [s] (a metric).
    """

    q_target: np.ndarray
    tau_ff: np.ndarray | None = None
    v_target: np.ndarray | None = None
    solve_time_s: float = 0.0
    #: per joint, the servo's PD gains scaled by this (0: a torque-controlled joint, the
    #: feed-forward alone); None: the robot file's gains
    pd_scale: np.ndarray | None = None
