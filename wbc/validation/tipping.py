"""Test bench: ramp a vertical load at the hands until the measured ZMP reaches the toe (eq. 11).

Talos stands in the bench's hold posture (hands in front) with fixed joint targets;
a downward force, split equally between the hands, acts at the grasp points
(``xfrc_applied`` on the hand bodies) and rises slowly (quasi-static). The measured
ZMP (ankle sensors, feet's weight added) moves towards the toe; the load at which it
comes within ``edge_tolerance`` of the toe edge is compared with eq. 11's prediction
(:func:`wbc.models.load_limit`) for the posture measured before loading and at the limit
(the PD joints give a little under the load, which moves the CoM and the hands).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from wbc.models import GRAVITY, cop_from_foot_wrenches, load_limit
from wbc.models.polygon import convex_hull
from wbc.sim.support import sole_corners
from wbc.validation.held_box import ANKLES, HANDS, HeldBoxBench, hold_posture


@dataclass(frozen=True)
class TipResult:
    """Measured and predicted toe-side load limits.

    Attributes:
        f_measured: total downward hand load [N] at which the measured ZMP reaches the toe
            (its last 40 N before the peak, linear in the load, extrapolated to the edge).
        f_stop: load [N] at which the ramp stopped (ZMP within ``edge_tolerance`` of the toe,
            or falling back: the foot tips).
        f_predicted: eq. 11 for the posture measured before loading [N].
        f_predicted_at_limit: eq. 11 for the posture measured at the limit [N].
        toe_x: x of the support polygon's front edge on the load's line [m].
        load: applied load trace [N], shape (n,).
        zmp: measured ZMP trace [m], shape (n, 2).
        zmp_static: x of the static model's ZMP ``(M g x_G + F x_H) / (M g + F)`` on the
            posture measured at each tick [m], shape (n,).
        tipped: the ZMP reached the edge before the ramp ended.
        saturated: joints at their effort limit when the ramp stopped (then an actuator,
            not the support polygon, limited the load).
    """

    f_measured: float
    f_stop: float
    f_predicted: float
    f_predicted_at_limit: float
    toe_x: float
    load: np.ndarray
    zmp: np.ndarray
    zmp_static: np.ndarray
    tipped: bool
    saturated: list[str]


class TippingBench:
    """Quasi-static hand-load ramp on a standing robot.

    Args:
        robot: robot name (the held-box bench's posture and effort limits).
        grasp_point: where the left grasp frame is (the right one mirrored) [m]; default
            the held-box bench's.
        rate: load ramp rate [N/s].
        max_load: end of the ramp [N].
        edge_tolerance: the ZMP counts as at the toe within this distance [m].
        ramp_in: time [s] over which the ramp rate rises from 0 to ``rate``.
    """

    def __init__(
        self,
        robot: str = "talos",
        grasp_point: tuple[float, float, float] | None = None,
        rate: float = 80.0,
        max_load: float = 600.0,
        edge_tolerance: float = 0.003,
        ramp_in: float = 1.5,
    ) -> None:
        self.bench = HeldBoxBench(robot, None)
        if grasp_point is not None:
            self.bench.q_hold = hold_posture(self.bench.robot, grasp_point)
            self.bench.reset()
        self.rate, self.max_load, self.edge_tolerance = rate, max_load, edge_tolerance
        self.ramp_in = ramp_in

        self.robot = self.bench.robot
        self._data = self.robot.model.createData()

    def _posture(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """CoM [m] (3,), grasp points [m] (2, 3), support polygon [m] (n, 2) from kinematics."""
        model, data = self.robot.model, self._data
        com = pin.centerOfMass(model, data, q)
        pin.framesForwardKinematics(model, data, q)
        hands = np.array([data.oMf[self.robot.frame_id(self.robot.frame(h))].translation
                          for h in HANDS])  # fmt: skip
        corners = sole_corners(self.robot, data)
        polygon = convex_hull(np.vstack([c[:, :2] for c in corners.values()]))
        return com, hands, polygon

    def _static_zmp(self, q: np.ndarray, load: float) -> float:
        """x of eq. 9's static ZMP [m] under ``load`` [N] at the hands, posture ``q``."""
        com, hands, _ = self._posture(q)
        w = self.robot.mass * GRAVITY
        return float((w * com[0] + load * hands[:, 0].mean()) / (w + load))

    def _limit(self, q: np.ndarray) -> tuple[float, float]:
        com, hands, polygon = self._posture(q)
        limit = load_limit(self.robot.mass, com, hands, polygon)
        return limit.f_max_toe, float(limit.zmp_at_toe[0])

    def run(self, settle: float = 1.0) -> TipResult:
        """Settle, then ramp the load until the ZMP is at the toe (or ``max_load``)."""
        sim, mm = self.bench.sim, self.bench.sim.mm
        q_target = self.bench.q_hold[7:]
        for _ in range(round(settle / sim.dt)):
            sim.step(q_target)
        q0 = sim.read_sensors().q
        f_pred, toe_x = self._limit(q0)
        bodies = [int(mm.model.site_bodyid[mm.frame_sites[h]]) for h in HANDS]
        sites = [mm.frame_sites[h] for h in HANDS]
        feet = [mm.ft[r].mass_below for r in ANKLES]
        loads, zmps, static = [], [], []
        tipped, load, q_limit, t, peak_x = False, 0.0, q0, 0.0, -np.inf
        while load < self.max_load:
            # the rate itself ramps in over ramp_in [s]: a sudden rate would excite the
            # robot's ankle-sway mode (~1.2 Hz, lightly damped) and the ZMP would overshoot
            u = min(t / self.ramp_in, 1.0)
            load += self.rate * u * u * (3.0 - 2.0 * u) * sim.dt
            t += sim.dt
            f = np.array([0.0, 0.0, -0.5 * load])
            for b, s in zip(bodies, sites, strict=True):
                lever = sim.data.site_xpos[s] - sim.data.xipos[b]
                sim.data.xfrc_applied[b] = np.r_[f, np.cross(lever, f)]  # at the grasp point
            sim.step(q_target)
            r = sim.read_sensors()
            ankles = [r.wrenches[a] for a in ANKLES]
            foot_coms = [sim.data.subtree_com[mm.ft[a].body_id] for a in ANKLES]
            zmp = cop_from_foot_wrenches(
                [w.point for w in ankles], [w.force for w in ankles], [w.torque for w in ankles],
                foot_masses=feet, foot_coms=foot_coms,
            )  # fmt: skip
            loads.append(load)
            zmps.append(zmp[:2])
            static.append(self._static_zmp(r.q, load))
            q_limit = r.q
            # at the toe, or the foot tips (the ZMP falls back while the load still rises)
            peak_x = max(peak_x, zmp[0])
            if zmp[0] >= toe_x - self.edge_tolerance or (load > 50.0 and zmp[0] < peak_x - 0.002):
                tipped = True
                break
        force = sim.data.actuator_force[mm.actuator_index]
        saturated = [
            n
            for n, f, limit in zip(self.robot.joint_names, force, mm.effort_limit, strict=True)
            if abs(f) > 0.99 * limit
        ]
        sim.data.xfrc_applied[:] = 0.0
        f_at_limit, _ = self._limit(q_limit)
        # the ZMP is linear in the load near the edge: extrapolate the last 40 N to the toe
        L, Z = np.array(loads), np.array(zmps)[:, 0]
        peak = int(np.argmax(Z))
        fit = (L > L[peak] - 40.0) & (np.arange(len(L)) <= peak)
        slope, offset = np.polyfit(L[fit], Z[fit], 1)
        return TipResult(
            f_measured=float((toe_x - offset) / slope),
            f_stop=loads[-1],
            f_predicted=f_pred,
            f_predicted_at_limit=f_at_limit,
            toe_x=toe_x,
            load=np.array(loads),
            zmp=np.array(zmps),
            zmp_static=np.array(static),
            tipped=tipped,
            saturated=saturated,
        )
