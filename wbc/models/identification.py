"""Online identification of a held object's mass and CoG (eqs. 14, 15, 21-24, corrected).

* Mass: least squares on ``sum_j f_Hj = m_o (g - ddp_o)`` (eq. 21; the paper's
  static form is ``ddp_o = 0``), accumulated recursively in information form.
* CoG from the wrist moments: ``N = sum_j (p_Hj - o) x f_Hj + tau_Hj = m_o (R c) x g``
  (eq. 23 about a grasp point ``o``) with ``c`` the CoG in the grasp frame
  ``(o, R)``. In the grasp frame ``R^T N = -[R^T g]x (m_o c)``: linear in
  ``m_o c``. One orientation leaves the component along gravity unobservable
  (eq. 24's ``g phi``); samples at two or more orientations (a tilt of the
  held object) make it observable (stacked least squares, Arai & Nakamura).
* Horizontal CoG from the ZMP (eqs. 14/15 corrected):
  ``x_o = mean_j[x_Z(j)] + M mean_j[x_Z(j) - x_G(j)] / m_o``.

Wrist sensors also weigh the hands: give each hand's mass and CoM
(:class:`HandModel`, from the robot model) and the sensor orientations to
remove them exactly at any orientation; :meth:`ObjectIdentifier.tare` before
contact removes what is left (sensor offsets, or the whole hand weight when no
hand model is given, which is then exact only while the hands keep the
orientation they had at the tare). Samples before lift-off (object still on its support)
are excluded by a :class:`LiftOffDetector`.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from wbc.models._common import (
    GRAVITY,
    FloatArray,
    ModelError,
    cross3,
    cross_rows,
    points,
    skew,
    vector,
)
from wbc.models.lift_off import LiftOffDetector


@dataclass(frozen=True)
class HandModel:
    """What a wrist sensor carries besides the object.

    Attributes:
        mass: mass below the sensor [kg].
        com: its CoM in the sensor frame [m], shape (3,).
    """

    mass: float
    com: ArrayLike = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class WristSample:
    """One tick of wrist sensing, world frame (wrench applied to the robot, torque about p_H).

    Attributes:
        p_hands: wrist sensor points [m], shape (k, 3).
        f_hands: forces [N], shape (k, 3).
        tau_hands: torques about p_hands [N m], shape (k, 3).
        R_world_grasp: orientation of the grasp (object) frame, shape (3, 3); identity if None.
        p_grasp: grasp-frame origin o [m], shape (3,); the mean wrist point if None.
        object_acc: object acceleration [m/s^2], shape (3,); zero (quasi-static) if None.
        zmp: measured ZMP (ankle sensors) [m], shape (2,) or (3,); skipped if None.
        com: robot CoM from kinematics [m], shape (3,); needed with ``zmp``.
        R_world_hands: sensor orientations, shape (k, 3, 3); needed with hand models.
    """

    p_hands: ArrayLike
    f_hands: ArrayLike
    tau_hands: ArrayLike
    R_world_grasp: ArrayLike | None = None
    p_grasp: ArrayLike | None = None
    object_acc: ArrayLike | None = None
    zmp: ArrayLike | None = None
    com: ArrayLike | None = None
    R_world_hands: ArrayLike | None = None


@dataclass(frozen=True)
class ObjectEstimate:
    """Current identification result.

    Attributes:
        mass: object mass [kg] (nan before lift-off).
        mass_std: its standard deviation [kg].
        com: object CoG in the world at the last sample's grasp pose [m], shape (3,);
            z is the grasp-frame origin's height while not observable.
        com_std: standard deviations [m], shape (3,); inf for an unobservable component.
        com_grasp: CoG in the grasp frame [m], shape (3,).
        com_grasp_std: its standard deviations [m], shape (3,) (grasp-frame axes; inf on
            the axis closest to gravity while the vertical is not observable).
        com_from_zmp: horizontal CoG from the ZMP [m], shape (2,) (nan if no ZMP samples).
        com_from_zmp_std: its standard deviation [m], shape (2,).
        vertical_observable: the samples span enough orientations for the vertical CoG.
        lifted: lift-off has been detected.
        n_samples: samples used (after lift-off).
    """

    mass: float
    mass_std: float
    com: FloatArray
    com_std: FloatArray
    com_grasp: FloatArray
    com_from_zmp: FloatArray
    com_from_zmp_std: FloatArray
    vertical_observable: bool
    lifted: bool
    n_samples: int
    com_grasp_std: FloatArray = field(default_factory=lambda: np.full(3, np.inf))


@dataclass
class _Accumulator:
    """Normal equations of a linear least-squares problem ``y = Phi theta``."""

    size: int
    info: FloatArray = field(init=False)
    rhs: FloatArray = field(init=False)
    yy: float = 0.0
    rows: float = 0.0

    def __post_init__(self) -> None:
        self.info = np.zeros((self.size, self.size))
        self.rhs = np.zeros(self.size)

    def add(self, phi: FloatArray, y: FloatArray, forgetting: float) -> None:
        self.info = forgetting * self.info + phi.T @ phi
        self.rhs = forgetting * self.rhs + phi.T @ y
        self.yy = forgetting * self.yy + float(y @ y)
        self.rows = forgetting * self.rows + len(y)

    def residual_variance(self, theta: FloatArray, dof: int) -> float:
        sse = self.yy - 2.0 * theta @ self.rhs + theta @ self.info @ theta
        return max(float(sse), 0.0) / max(self.rows - dof, 1.0)


_EYE3 = np.eye(3)


def com_from_wrist_moments(
    p_hands: ArrayLike, f_hands: ArrayLike, tau_hands: ArrayLike, mass: float, g: float = GRAVITY
) -> FloatArray:
    """Eq. 24 corrected: horizontal CoG ``(g x N) / (m_o g^T g)`` [m], shape (3,) (z = 0).

    ``N = sum_j p_Hj x f_Hj + tau_Hj`` about the world origin; the vertical
    component (``g phi``) is not observable from one orientation and is returned as 0.
    """
    p_H = points(p_hands, "p_hands")
    f_H = points(f_hands, "f_hands", len(p_H))
    tau_H = points(tau_hands, "tau_hands", len(p_H))
    moment = (cross_rows(p_H, f_H) + tau_H).sum(axis=0)
    g_vec = np.array([0.0, 0.0, -g])
    return cross3(g_vec, moment) / (mass * (g_vec @ g_vec))


class ObjectIdentifier:
    """Streaming identification of a held object's mass and CoG.

    Args:
        robot_mass: robot mass M [kg] for the ZMP-based CoG (hands included); None to skip it.
        lift_detector: lift-off detector; a default :class:`LiftOffDetector` if None.
        forgetting: exponential forgetting factor per sample (1 = plain least squares).
        observability_ratio: smallest eigenvalue ratio of the CoG information matrix
            for a direction to count as observable.
        hand_models: one :class:`HandModel` per wrist sensor, removed from every sample.
        g: gravity magnitude [m/s^2].
    """

    def __init__(
        self,
        robot_mass: float | None = None,
        lift_detector: LiftOffDetector | None = None,
        forgetting: float = 1.0,
        observability_ratio: float = 1e-3,
        hand_models: Sequence[HandModel] | None = None,
        g: float = GRAVITY,
    ) -> None:
        if not 0.0 < forgetting <= 1.0:
            raise ModelError(f"forgetting must be in (0, 1], got {forgetting}")
        self.robot_mass = robot_mass
        self.detector = lift_detector if lift_detector is not None else LiftOffDetector()
        self.forgetting = forgetting
        self.observability_ratio = observability_ratio
        self.g_vec = np.array([0.0, 0.0, -g])
        self.hand_models = list(hand_models) if hand_models is not None else None
        self._tare_sum: FloatArray | None = None
        self._tare_count = 0
        self._pending: deque[WristSample] = deque(maxlen=self.detector.window)
        self._mass = _Accumulator(1)
        self._moment = _Accumulator(3)
        self._zmp_sums = np.zeros((5, 2))  # sum xZ, sum d, sum xZ^2, sum d^2, sum xZ d
        self._zmp_count = 0
        self._n = 0
        self._last_pose = (np.eye(3), np.zeros(3))

    # -- tare ---------------------------------------------------------------
    def tare(self, sample: WristSample) -> None:
        """Add a sample taken before contact: its mean wrench is the hands' own, removed later."""
        wrench = self._without_hands(sample)
        self._tare_sum = wrench if self._tare_sum is None else self._tare_sum + wrench
        self._tare_count += 1

    @property
    def tare_wrench(self) -> FloatArray:
        """Mean pre-contact wrench [f | tau] per hand [N, N m], shape (k, 6) (zeros if untared)."""
        if self._tare_sum is None:
            return np.zeros((0, 6))
        return self._tare_sum / self._tare_count

    def _without_hands(self, sample: WristSample) -> FloatArray:
        """The sample's wrenches [f | tau], shape (k, 6), minus the hand models' weight."""
        p_H = points(sample.p_hands, "p_hands")
        f_H = points(sample.f_hands, "f_hands", len(p_H))
        tau_H = points(sample.tau_hands, "tau_hands", len(p_H))
        # A new array: points() returns a float (k, 3) input as is, and the caller's
        # arrays must not lose the hands' weight (twice for the same arrays fed twice).
        wrench = np.hstack([f_H, tau_H])
        if self.hand_models is None:
            return wrench
        if len(self.hand_models) != len(p_H) or sample.R_world_hands is None:
            raise ModelError(
                f"{len(self.hand_models)} hand models need R_world_hands for {len(p_H)} hands"
            )
        R_h = np.asarray(sample.R_world_hands, dtype=float).reshape(len(p_H), 3, 3)
        for j, hand in enumerate(self.hand_models):
            weight = hand.mass * self.g_vec
            wrench[j, :3] -= weight
            wrench[j, 3:] -= cross3(R_h[j] @ np.asarray(hand.com, dtype=float), weight)
        return wrench

    def restart(self, forgetting: float | None = None) -> None:
        """Forget every sample so far, keep the tare and the lift-off state.

        For a still hold after a transient (the lift, the stand-up) whose samples bias the
        estimate: the hold's samples alone are then used, with ``forgetting`` (default: as
        before; 1 keeps them all).
        """
        if forgetting is not None:
            if not 0.0 < forgetting <= 1.0:
                raise ModelError(f"forgetting must be in (0, 1], got {forgetting}")
            self.forgetting = forgetting
        self._pending.clear()
        self._mass = _Accumulator(1)
        self._moment = _Accumulator(3)
        self._zmp_sums = np.zeros((5, 2))
        self._zmp_count = 0
        self._n = 0

    # -- streaming ----------------------------------------------------------
    def update(self, sample: WristSample) -> ObjectEstimate:
        """Process one tick and return the estimate (:meth:`push` is the cheap form)."""
        self.push(sample)
        return self.estimate

    def push(self, sample: WristSample) -> None:
        """Process one tick without building the estimate (~50 us); read :attr:`estimate` later."""
        wrench = self._without_hands(sample)
        if self._tare_sum is not None:
            if self._tare_sum.shape != wrench.shape:
                raise ModelError(f"tare has {len(self._tare_sum)} hands, sample has {len(wrench)}")
            wrench = wrench - self.tare_wrench
        load = -float(wrench[:, 2].sum())
        was_lifted = self.detector.lifted
        tared = WristSample(
            sample.p_hands, wrench[:, :3], wrench[:, 3:], sample.R_world_grasp,
            sample.p_grasp, sample.object_acc, sample.zmp, sample.com,
        )  # fmt: skip
        if self.detector.update(load):
            if not was_lifted:  # the plateau window already held the object
                for old in self._pending:
                    self._accumulate(old)
                self._pending.clear()
            self._accumulate(tared)
        else:
            self._pending.append(tared)

    def _accumulate(self, s: WristSample) -> None:
        p_H = points(s.p_hands, "p_hands")
        f_H = np.asarray(s.f_hands, dtype=float)
        tau_H = np.asarray(s.tau_hands, dtype=float)
        R = _EYE3 if s.R_world_grasp is None else np.asarray(s.R_world_grasp, dtype=float)
        o = p_H.mean(axis=0) if s.p_grasp is None else vector(s.p_grasp, 3, "p_grasp")
        acc = np.zeros(3) if s.object_acc is None else vector(s.object_acc, 3, "object_acc")
        g_eff = self.g_vec - acc
        self._mass.add(g_eff[:, None], f_H.sum(axis=0), self.forgetting)
        moment = (cross_rows(p_H - o, f_H) + tau_H).sum(axis=0)
        self._moment.add(-skew(R.T @ g_eff), R.T @ moment, self.forgetting)
        if s.zmp is not None and s.com is not None and self.robot_mass is not None:
            z = np.asarray(s.zmp, dtype=float)[:2]
            d = z - vector(s.com, 3, "com")[:2]
            self._zmp_sums += np.stack([z, d, z * z, d * d, z * d])
            self._zmp_count += 1
        self._last_pose = (R, o)
        self._n += 1

    # -- results ------------------------------------------------------------
    @property
    def estimate(self) -> ObjectEstimate:
        """The current :class:`ObjectEstimate`."""
        nan3 = np.full(3, np.nan)
        if self._n == 0 or self._mass.info[0, 0] <= 0:
            return ObjectEstimate(
                np.nan, np.inf, nan3, np.full(3, np.inf), nan3, np.full(2, np.nan),
                np.full(2, np.inf), False, self.detector.lifted, 0,
            )  # fmt: skip
        mass = float(self._mass.rhs[0] / self._mass.info[0, 0])
        mass_var = self._mass.residual_variance(np.array([mass]), 1) / self._mass.info[0, 0]
        theta, theta_cov, observable = self._solve_moment()
        com_grasp = theta / mass
        cov_c = theta_cov / mass**2 + np.outer(theta, theta) * mass_var / mass**4
        R, o = self._last_pose
        com = o + R @ com_grasp
        com_std = np.sqrt(np.clip(np.diag(R @ cov_c @ R.T), 0.0, None))
        grasp_std = np.sqrt(np.clip(np.diag(cov_c), 0.0, None))
        if not observable:
            com_std[2] = np.inf
            # the unobservable direction is gravity's in the grasp frame: inf on the axis
            # closest to it
            grasp_std[int(np.argmax(np.abs(R.T @ self.g_vec)))] = np.inf
        zmp_com, zmp_std = self._zmp_estimate(mass)
        return ObjectEstimate(
            mass=mass,
            mass_std=float(np.sqrt(mass_var)),
            com=com,
            com_std=com_std,
            com_grasp=com_grasp,
            com_from_zmp=zmp_com,
            com_from_zmp_std=zmp_std,
            vertical_observable=observable,
            lifted=self.detector.lifted,
            n_samples=self._n,
            com_grasp_std=grasp_std,
        )

    def _solve_moment(self) -> tuple[FloatArray, FloatArray, bool]:
        """Least squares for m_o c in the grasp frame, pseudo-inverse on observable directions."""
        eigval, eigvec = np.linalg.eigh(self._moment.info)
        keep = eigval > self.observability_ratio * eigval.max()
        inv = (eigvec[:, keep] / eigval[keep]) @ eigvec[:, keep].T
        theta = inv @ self._moment.rhs
        sigma2 = self._moment.residual_variance(theta, int(keep.sum()))
        return theta, sigma2 * inv, bool(keep.all())

    def _zmp_estimate(self, mass: float) -> tuple[FloatArray, FloatArray]:
        k = self._zmp_count
        if k == 0 or self.robot_mass is None:
            return np.full(2, np.nan), np.full(2, np.inf)
        s_z, s_d, s_zz, s_dd, s_zd = self._zmp_sums / k
        ratio = self.robot_mass / mass
        com = s_z + ratio * s_d  # eqs. 14/15 corrected
        var = (s_zz - s_z**2) + ratio**2 * (s_dd - s_d**2) + 2 * ratio * (s_zd - s_z * s_d)
        return com, np.sqrt(np.clip(var, 0.0, None) / max(k - 1, 1))
