"""The compensation ablation (paper Fig. 8) on the real simulator, and eq. 11 from a run's log.

``lift_box_far`` holds the box at a long reach, where eq. 11 puts the uncompensated
limit within what the grasp holds. Ground truth (fell, ZMP margin from the ankle
sensors) is read for the assertions only.

As a script, it prints eq. 11's prediction for the posture logged in run folders::

    python tests/test_ablation.py runs/ablation/*/
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest

from wbc.models._common import GRAVITY, ModelError
from wbc.models.load_limit import load_limit
from wbc.models.polygon import convex_hull
from wbc.robot.model import load_robot

MASS_ABOVE_LIMIT = 22.5  # [kg] eq. 11 gives 21.3 kg for lift_box_far's uncompensated hold
SOLE_CENTRE = np.array([-0.0058, 0.0])  # [m] robots/talos.yaml sole.center, in the sole frame


def posture(run_dir: Path, phase: str = "hold", last_s: float = 1.0) -> dict[str, np.ndarray]:
    """Mean robot CoM, wrist points and sole positions over the last ``last_s`` [s] of ``phase``.

    All from the controller's own signals in ``log.npz`` (encoder CoM ``com``, the
    identified object CoG ``com_estimate``, wrist sensor points ``p_*_wrist``, foot
    references), none from simulator truth.
    """
    log = np.load(run_dir / "log.npz")
    meta = json.loads(str(log["_meta"]))
    index = meta["phases"].index(phase)
    rows = np.flatnonzero(log["phase"] == index)
    if len(rows) == 0:
        raise ValueError(f"{run_dir}: phase {phase!r} never ran")
    t = log["time"][rows]
    rows = rows[t >= t[-1] - last_s]
    keys = ("com", "p_left_wrist", "p_right_wrist", "zmp", "com_estimate")
    out = {k: np.nanmean(log[k][rows], axis=0) for k in keys}
    out["left_foot"], out["right_foot"] = log["left_foot"][rows[-1]], log["right_foot"][rows[-1]]
    out["sole"] = np.asarray(meta["sole"], dtype=float)  # [length, width] [m]
    return out


def support_polygon(p: dict[str, np.ndarray]) -> np.ndarray:
    """Hull of both sole rectangles [m], shape (n, 2); the feet stay level and straight here."""
    hl, hw = 0.5 * p["sole"]
    corners = np.array([[hl, hw], [-hl, hw], [-hl, -hw], [hl, -hw]]) + SOLE_CENTRE
    return convex_hull(np.vstack([p[f"{s}_foot"][:2] + corners for s in ("left", "right")]))


def eq11_prediction(run_dir: Path, robot_mass: float, phase: str = "hold") -> dict[str, float]:
    """Eq. 11 (2-D, :func:`load_limit`) for the posture logged in ``run_dir``.

    The load point is the identified object CoG (where the box's weight acts; the wrist
    sensor points are 3-4 cm behind it), the wrists' midpoint if nothing was identified.

    Returns:
        limit_kg: largest box [kg] before the ZMP reaches the toe-side edge; limit_2cm_kg:
        the same with a 2 cm margin (edge moved 2 cm inwards); com_x, hand_x, toe_x [m].
    """
    p = posture(Path(run_dir), phase)
    poly = support_polygon(p)
    if np.all(np.isfinite(p["com_estimate"])):
        hands = p["com_estimate"][None, :]
    else:
        hands = np.stack([p["p_left_wrist"], p["p_right_wrist"]])
    lim = load_limit(robot_mass, p["com"], hands, poly)
    toe = float(poly[:, 0].max())
    hand_x = float(hands[:, 0].mean())
    # 2 cm margin: the same ray, stopping 2 cm short of the toe (l_t - 0.02).
    l_t2 = max(lim.l_t - 0.02, 0.0)
    weight = robot_mass * GRAVITY
    d = hand_x - float(p["com"][0])
    s2 = l_t2 / d if d > 0 else np.inf
    f2 = weight * s2 / (1.0 - s2) if s2 < 1.0 else np.inf
    return {
        "limit_kg": lim.f_max_toe / GRAVITY,
        "limit_2cm_kg": f2 / GRAVITY,
        "com_x": float(p["com"][0]),
        "hand_x": hand_x,
        "toe_x": toe,
        "l_t": lim.l_t,
    }


def margin_after_lift(run_dir: Path) -> float:
    """Smallest measured ZMP margin [m] from ``stand_up`` on (ankle sensors, ``log.npz``).

    The lift-off itself puts the ZMP on the edge for ~50 ms in every mode (the wrist load
    jumps to the full weight as the box leaves its stand, docs/results.md), so it is left out.
    """
    log = np.load(run_dir / "log.npz")
    meta = json.loads(str(log["_meta"]))
    after = log["phase"] >= meta["phases"].index("stand_up")
    margins = log["zmp_margin"][after]
    return float(np.nanmin(margins)) if np.isfinite(margins).any() else -np.inf


def _run(mass: float, mode: str, out: Path) -> dict:
    from wbc.control.runner import run_scenario
    from wbc.scenario import load_scenario

    overrides = [f"world.object.mass={mass}", f"controller.compensation={mode}"]
    scenario = load_scenario("lift_box_far", [*overrides, "phases.hold.duration=1.0"])
    return run_scenario(scenario, out, quiet=True).metrics


@pytest.mark.slow
def test_no_compensation_leaves_support_where_augmented_com_holds(tmp_path):
    """A box above eq. 11's uncompensated limit: ``none`` leaves the support polygon or
    falls, ``augmented_com`` holds it with the ZMP well inside."""
    mass = MASS_ABOVE_LIMIT
    none = _run(mass, "none", tmp_path / "none")
    assert none["fell"] or margin_after_lift(tmp_path / "none") < 0.0
    aug = _run(mass, "augmented_com", tmp_path / "augmented_com")
    assert not aug["fell"] and not aug["object_dropped"] and aug["success"]
    assert margin_after_lift(tmp_path / "augmented_com") > 0.02


def main(argv: list[str]) -> int:
    robot = load_robot("talos")
    print("| run | phase | com x [m] | load x [m] | toe x [m] | eq. 11 limit [kg] |", end="")
    print(" with 2 cm [kg] |")
    print("|---|---|---|---|---|---|---|")
    for arg in argv:
        for phase in ("hold",):
            try:
                e = eq11_prediction(Path(arg), robot.mass, phase)
            except (ValueError, ModelError) as err:
                print(f"| {Path(arg).name} | {phase} | {err} |")
                continue
            print(
                f"| {Path(arg).name} | {phase} | {e['com_x']:+.3f} | {e['hand_x']:.3f} | "
                f"{e['toe_x']:.3f} | {e['limit_kg']:.1f} | {e['limit_2cm_kg']:.1f} |"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
