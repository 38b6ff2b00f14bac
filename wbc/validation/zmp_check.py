"""The ZMP of every model on one logged held-box motion (eqs. 5/7, 6/8, ankle sensors).

Eq. 5/7 gets the wrist readings and the centroidal dynamics of the robot ABOVE the wrist
sensors (pinocchio from the logged q, v, a; the grippers below the sensors are inside the
measured wrenches); eq. 6/8 the whole robot plus the box's true CoG motion and angular
momentum rate; the ankle sensors' CoP adds the feet's weight below the sensors. Three
wrong forms (the whole robot's mass with the raw wrist wrenches, no hand torques, the
static form) show what each ingredient is worth.
"""

from __future__ import annotations

import numpy as np

from wbc.errors import SimulationError
from wbc.models import cop_from_foot_wrenches, zmp_from_hand_wrenches, zmp_from_object_dynamics
from wbc.validation.dynamics import CentroidalSplit
from wbc.validation.held_box import ANKLES, WRISTS, HeldBoxBench

#: Names of :func:`zmp_models`' ZMP series.
ZMP_MODELS = ("eq5", "eq6", "ankle", "contacts", "eq5_whole_mass", "eq5_no_torque", "eq5_static")


def zmp_models(bench: HeldBoxBench, duration: float, stride: int = 2) -> dict[str, np.ndarray]:
    """Run the bench's motion for ``duration`` [s] and evaluate every model each ``stride`` ticks.

    Returns:
        ZMP per model of :data:`ZMP_MODELS` [m], shape (n, 2) each; ``com_acc`` [m/s^2] and
        ``dL`` [N m] of the whole robot, shape (n, 3); ``part_masses`` [kg], shape (2,).
    """
    if bench.box is None:
        raise SimulationError("zmp_models needs a bench with a box")
    log = bench.run_motion(duration)
    mm = bench.sim.mm
    split = CentroidalSplit(bench.robot, [mm.ft[r].frame for r in WRISTS])
    feet = [mm.ft[r].mass_below for r in ANKLES]
    m_o = bench.box.mass
    out: dict[str, list[np.ndarray]] = {name: [] for name in (*ZMP_MODELS, "com_acc", "dL")}
    for k in range(0, len(log), stride):
        whole, above, _ = split.compute(log.q[k], log.v[k], log.a[k])
        p_H, f_H, tau_H = log.wrist_p[k], log.wrist_f[k], log.wrist_tau[k]
        M, c, a, dl = above.mass, above.com, above.com_acc, above.dL
        out["eq5"].append(zmp_from_hand_wrenches(M, c, a, p_H, f_H, tau_H, dl))
        p_o, a_o, dl_o = log.object_com[k], log.object_com_acc[k], log.object_dL[k]
        whole_args = (whole.mass, whole.com, whole.com_acc)
        out["eq6"].append(zmp_from_object_dynamics(*whole_args, m_o, p_o, a_o, whole.dL, dl_o))
        p_F, f_F, tau_F = log.ankle_p[k], log.ankle_f[k], log.ankle_tau[k]
        out["ankle"].append(
            cop_from_foot_wrenches(p_F, f_F, tau_F, foot_masses=feet, foot_coms=log.foot_com[k])
        )
        out["contacts"].append(log.true_cop[k])  # MuJoCo's contact forces (truth)
        out["eq5_whole_mass"].append(
            zmp_from_hand_wrenches(whole.mass, whole.com, whole.com_acc, p_H, f_H, tau_H, whole.dL)
        )
        out["eq5_no_torque"].append(zmp_from_hand_wrenches(M, c, a, p_H, f_H, None, dl))
        out["eq5_static"].append(zmp_from_hand_wrenches(M, c, np.zeros(3), p_H, f_H, tau_H))
        out["com_acc"].append(whole.com_acc)
        out["dL"].append(whole.dL)
    result = {k: np.array(v)[:, :2] if k in ZMP_MODELS else np.array(v) for k, v in out.items()}
    result["part_masses"] = np.array(split.part_masses())
    return result


def worst(a: np.ndarray, b: np.ndarray) -> float:
    """Largest horizontal distance between two ZMP series [m]."""
    return float(np.linalg.norm(a - b, axis=1).max())
