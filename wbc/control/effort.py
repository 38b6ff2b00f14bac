"""The held box brought in while the standing posture asks a joint for more than a share of
its effort limit.

A position-controlled humanoid holding a heavy box far ahead of it loads its torso and hip
pitch joints with the box's moment and, through the compensation that shifts its CoM back,
with its own upper body leaning back over the hips. When a joint's inverse statics
(:func:`wbc.control.statics.standing_torques`: the reference posture on its soles, the
measured load in the hands) exceed its effort limit, the actuator saturates and the posture
sags: Talos with a 20 kg box 0.34 m ahead needs 203 N m at its 200 N m torso pitch joint
standing and 166 N m at its 160 N m hip pitch joint in single support; in the first step the
pelvis pitched 12 degrees, the swing foot touched down 3 cm early and the body yawed 20
degrees, turning the grasp off the box. Brought 4 cm closer, both fell to 0.73 and 0.86 of
their limits.

:class:`EffortFit` measures that share each tick while the robot stands holding the box,
the worst of the standing split and of each single support (the walk to come: standing,
the 20 kg box asked 0.74-0.83 of the torso pitch's limit with the hand-over's upright torso
and was not brought in, and the side step's single supports fell), and, while it exceeds
``controller.effort.ratio`` (None: the robot file's
``balance.effort_ratio``), moves the held point towards the body at ``gain`` times the
excess (at most ``speed``), by at most ``max_pull``. The walks to the place stop that much
closer to it (:meth:`wbc.control.phases.Walk.goal`), so the box arrives where it would have.

The same share bounds the squeeze (:meth:`EffortFit.squeeze_bound`): the box pushes the
hands apart, and what the arms' joints can add to the load they carry is what they can
squeeze (the scenario's ``squeeze.max_force`` stays an upper bound).
"""

from __future__ import annotations

import numpy as np

from wbc.control.statics import standing_torques
from wbc.robot.model import Robot
from wbc.scenario.model import EffortConfig


class EffortFit:
    """How far the held box has been brought in, and the load share that asked for it.

    Args:
        robot: the robot (its effort limits: robots/*.yaml ``effort_limits``, else the URDF's).
        cfg: ``controller.effort``.
        ratio: the share of each joint's effort limit the standing posture may use [1]
            (0: off).
        dt: control period [s].
    """

    def __init__(self, robot: Robot, cfg: EffortConfig, ratio: float, dt: float) -> None:
        self.robot = robot
        self.cfg = cfg
        self.limit_ratio = ratio
        self.dt = dt
        self.limits = robot.effort_limits
        self._data = robot.model.createData()
        self.pulled = 0.0  # [m] the held point brought towards the body so far
        self.ratio = float("nan")  # [1] the last measured share of the most loaded joint
        self.joint = ""  # that joint's name

    def load_share(
        self, q: np.ndarray, share_left: float, hand_forces: dict[str, np.ndarray]
    ) -> tuple[float, str]:
        """The largest ``|tau_j| / limit_j`` [1] of the inverse statics of ``q``, shape (nq,),
        the weight split ``share_left`` [0, 1] between the soles, ``hand_forces`` [N] the
        box's force on each hand (shape (3,) by side), and that joint's name."""
        tau = standing_torques(self.robot, self._data, q, share_left, hand_forces)
        share = np.abs(tau) / self.limits
        j = int(np.argmax(share))
        return float(share[j]), self.robot.joint_names[j]

    def step(self, q: np.ndarray, share_left: float, hand_forces: dict[str, np.ndarray]) -> float:
        """One tick while standing with the box: how far [m] (>= 0) to bring the held point in
        now (arguments as :meth:`load_share`)."""
        if self.limit_ratio <= 0.0:
            return 0.0
        # the walk to come: each sole alone carries the robot in its single supports
        self.ratio, self.joint = max(
            self.load_share(q, share, hand_forces) for share in (share_left, 1.0, 0.0)
        )
        if self.ratio <= self.limit_ratio or self.pulled >= self.cfg.max_pull:
            return 0.0
        # In proportion to the excess: the posture (and with it the share) follows the held
        # point through the IK and the compensation's blends with a lag of about a second;
        # at the full speed throughout, the 20 kg box was brought in 9.4 cm where 4 cm did.
        speed = min(self.cfg.gain * (self.ratio - self.limit_ratio), self.cfg.speed)
        step = min(speed * self.dt, self.cfg.max_pull - self.pulled)
        self.pulled += step
        return step

    #: [N] the trial squeeze whose torques give the squeeze's share per newton
    _TRIAL_N = 100.0

    def squeeze_bound(
        self,
        q: np.ndarray,
        share_left: float,
        hand_forces: dict[str, np.ndarray],
        normals: dict[str, np.ndarray],
    ) -> float:
        """The largest squeeze per hand [N] with which no joint of the standing posture ``q``
        (shape (nq,)) holding ``hand_forces`` (as :meth:`load_share`) asks for more than the
        ratio of its limit: the box pushes each hand out along its palm ``normal`` (world,
        unit, into the box; shape (3,) by side), the torques are linear in the squeeze, and
        the joints it loads (the arms') bound it. ``inf`` when off (ratio 0).

        Talos in the 20 kg box's carry posture: about 190 N at 0.8 of the shoulders' 150 N m
        (saturated at 235 N: at 240 N the arms dropped a 15 kg box); 15 kg: 207-222 N."""
        if self.limit_ratio <= 0.0:
            return float("inf")
        tau0 = standing_torques(self.robot, self._data, q, share_left, hand_forces)
        trial = {s: hand_forces[s] - self._TRIAL_N * normals[s] for s in hand_forces}
        per_n = (standing_torques(self.robot, self._data, q, share_left, trial) - tau0) / (
            self._TRIAL_N
        )
        loaded = np.abs(per_n) > 1e-4  # [N m / N]: the arms; the squeeze cancels elsewhere
        if not np.any(loaded):
            return float("inf")
        room = self.limit_ratio * self.limits[loaded] - np.sign(per_n[loaded]) * tau0[loaded]
        return max(float(np.min(room / np.abs(per_n[loaded]))), 0.0)
