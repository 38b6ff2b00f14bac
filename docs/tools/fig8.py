"""Fig. 8 (the robot without the compensation falls) from a `wbc sweep` over the box mass
and the compensation mode: a CSV of the runs and a plot of the least ZMP margin per mass.

wbc sweep lift_box_far --grid world.object.mass=0,10,20,22.5,25 \\
    --grid controller.compensation=none,augmented_com --jobs 2 --out runs/fig8_lift_box_far
python docs/tools/fig8.py runs/fig8_lift_box_far/sweep.csv docs/data/fig8_lift_box_far.csv \\
    docs/img/fig8_lift_box_far.png
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

COLUMNS = ("world.object.mass", "controller.compensation", "status", "fell", "fall_phase",
           "min_zmp_margin_m", "max_zmp_shift_lift_m", "lift_refused", "lift_limit_n")  # fmt: skip


def _float(value: str) -> float | None:
    try:
        return float(value)
    except ValueError:
        return None


def main(sweep: Path, out_csv: Path, out_png: Path) -> None:
    with open(sweep, newline="") as f:
        runs = [{k: r.get(k, "") for k in COLUMNS} for r in csv.DictReader(f)]
    runs.sort(key=lambda r: (r["controller.compensation"], float(r["world.object.mass"])))
    with open(out_csv, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(runs)
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for mode, color in (("none", "tab:red"), ("waist_shift", "tab:green"),
                        ("augmented_com", "tab:blue")):  # fmt: skip
        rows = [r for r in runs if r["controller.compensation"] == mode]
        if not rows:
            continue
        mass = [float(r["world.object.mass"]) for r in rows]
        margin = [100.0 * (_float(r["min_zmp_margin_m"]) or 0.0) for r in rows]
        ax.plot(mass, margin, "-o", color=color, label=mode)
        for m, g, r in zip(mass, margin, rows, strict=True):
            if r["fell"].lower() == "true":
                ax.plot(m, g, "x", color="k", ms=10, mew=2)
            elif r["lift_refused"].lower() == "true":  # the load limit (eq. 11) refused it
                ax.plot(m, g, "s", mfc="none", color="k", ms=10)
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xlabel("box mass [kg]")
    ax.set_ylabel("least ZMP margin [cm]")
    ax.set_title("lift_box_far (x: fell; square: lift refused by the load limit)", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out_png, dpi=120)


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]), Path(sys.argv[3]))
