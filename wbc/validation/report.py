"""Run the validation benches and print their figures as Markdown tables.

python -m wbc.validation.report            # all three (about 1 min of simulation)
python -m wbc.validation.report zmp lift   # a subset: zmp, lift, tipping
"""

from __future__ import annotations

import sys

import numpy as np

from wbc.robot.world import ObjectConfig
from wbc.sim.sensors import SensorNoise
from wbc.validation.held_box import HeldBoxBench
from wbc.validation.lift import LiftBench
from wbc.validation.tipping import TippingBench
from wbc.validation.zmp_check import worst, zmp_models

ZMP_BOXES = {  # name: robot, mass [kg], size [m], CoG offset [m]
    "Talos, 8 kg, CoG (3, -2, 4) cm": ("talos", 8.0, (0.25, 0.35, 0.25), (0.03, -0.02, 0.04)),
    "Talos, 3 kg, CoG (-4, 3, -2) cm": ("talos", 3.0, (0.2, 0.3, 0.2), (-0.04, 0.03, -0.02)),
    "G1, 2 kg, CoG (2, -1, 2) cm": ("g1", 2.0, (0.15, 0.25, 0.15), (0.02, -0.01, 0.02)),
}
LIFTS = [
    (3.0, (0.04, 0.03, -0.03), False),
    (8.0, (0.03, -0.02, 0.04), False),
    (12.0, (-0.04, -0.04, 0.04), False),
    (12.0, (0.04, 0.04, -0.04), False),
    (3.0, (0.04, 0.03, -0.03), True),
    (12.0, (-0.04, -0.04, 0.04), True),
]
GRASPS = [(0.35, 0.19, 0.88), (0.40, 0.19, 0.90), (0.45, 0.19, 0.92)]


def _mm(a: np.ndarray, b: np.ndarray) -> str:
    d = np.linalg.norm(a - b, axis=1)
    return f"{1e3 * d.max():.2f} / {1e3 * np.sqrt(np.mean(d**2)):.2f}"


def zmp_table() -> None:
    print("## ZMP on a held-box motion (3 s at 1 kHz), max / rms [mm]\n")
    print("| box | eq5 vs ankle | eq6 vs ankle | eq5 vs eq6 | contacts vs ankle "
          "| whole M | no hand torque | static |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|")
    for name, (robot, mass, size, offset) in ZMP_BOXES.items():
        box = ObjectConfig(mass=mass, size=size, com_offset=offset)
        z = zmp_models(HeldBoxBench(robot, box), duration=3.0)
        a = z["ankle"]
        cells = [_mm(z["eq5"], a), _mm(z["eq6"], a), _mm(z["eq5"], z["eq6"]),
                 _mm(z["contacts"], a), _mm(z["eq5_whole_mass"], a),
                 _mm(z["eq5_no_torque"], a), _mm(z["eq5_static"], a)]  # fmt: skip
        print(f"| {name} | " + " | ".join(cells) + " |")
        span = 1e3 * (a.max(axis=0) - a.min(axis=0))
        print(f"|  ZMP span x, y [mm]: {span[0]:.0f}, {span[1]:.0f}; worst eq5 "
              f"{1e3 * worst(z['eq5'], a):.2f} mm | | | | | | | |")  # fmt: skip


def lift_table() -> None:
    print("\n## Identification on lifts (Talos, welded box off a stand, 20 deg tilt)\n")
    print("| mass [kg] | CoG offset [cm] | F/T noise | mass err [%] | CoG err x, y, z [mm] "
          "| ZMP-based CoG err x, y [mm] | lift-off after [s] |")  # fmt: skip
    print("|---|---|---|---|---|---|---|")
    for mass, off, noisy in LIFTS:
        noise = SensorNoise(force_std=2.0, torque_std=0.2, seed=3) if noisy else None
        box = ObjectConfig(mass=mass, size=(0.25, 0.35, 0.25), com_offset=off)
        r = LiftBench(box, noise=noise).run()
        e, z = 1e3 * r.com_error, 1e3 * r.zmp_com_error
        print(f"| {mass:g} | {100 * np.array(off)} | {'2 N / 0.2 N m' if noisy else '-'} "
              f"| {100 * r.mass_error:+.2f} | {e[0]:+.1f}, {e[1]:+.1f}, {e[2]:+.1f} "
              f"| {z[0]:+.1f}, {z[1]:+.1f} | {r.lift_off_time:.3f} |")  # fmt: skip


def tipping_table() -> None:
    print("\n## Eq. 11 vs a quasi-static load ramp (Talos, 80 N/s)\n")
    print("| grasp point [m] | measured [N] | eq. 11, loaded posture [N] | eq. 11, unloaded "
          "posture [N] | saturated |")  # fmt: skip
    print("|---|---|---|---|---|")
    for gp in GRASPS:
        r = TippingBench("talos", grasp_point=gp).run()
        f = r.f_measured
        print(f"| {gp} | {f:.1f} | {r.f_predicted_at_limit:.1f} "
              f"({100 * (r.f_predicted_at_limit / f - 1):+.1f} %) | {r.f_predicted:.1f} "
              f"({100 * (r.f_predicted / f - 1):+.1f} %) | {r.saturated or '-'} |")  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    parts = argv if argv else ["zmp", "lift", "tipping"]
    tables = {"zmp": zmp_table, "lift": lift_table, "tipping": tipping_table}
    for part in parts:
        tables[part]()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
