"""The lift's ZMP shift with and without the compensation (docs/results.md, "The lift").

Reads run folders (scenario, box mass and compensation from their metrics.json) and writes
one CSV row per run: the metrics' ``max_zmp_shift_lift_m``, and from ``log.npz`` the lift
phase's least ZMP margin and the measured ZMP's offset from its reference (x, mean over the
lift's last :data:`END_S`); prints the Markdown table::

    python docs/tools/lift_table.py runs/lift/*/ docs/data/lift_compensation.csv
"""

from __future__ import annotations

import csv
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

FIELDS = (
    "scenario", "mass_kg", "compensation", "success", "max_zmp_shift_lift_m",
    "lift_min_zmp_margin_m", "lift_end_zmp_offset_m", "min_zmp_margin_m",
)  # fmt: skip
#: [s] the end of the lift over which the ZMP's offset from its reference is averaged
END_S = 0.25


def row(run: Path) -> dict[str, Any]:
    """One run's row (see :data:`FIELDS`), from its metrics.json and log.npz."""
    metrics = json.loads((run / "metrics.json").read_text())
    with np.load(run / "log.npz") as log:
        lift = json.loads(str(log["_meta"]))["phases"].index("lift")
        rows = np.flatnonzero(log["phase"] == lift)
        margin = float(np.nanmin(log["zmp_margin"][rows]))
        end = rows[log["time"][rows] >= log["time"][rows[-1]] - END_S]
        offset = np.nanmean(log["zmp"][end] - log["zmp_ref"][end], axis=0)
    return {
        "scenario": metrics["scenario"],
        "mass_kg": round(float(metrics["true_object_mass_kg"]), 3),
        "compensation": metrics["compensation"],
        "success": metrics["success"],
        "max_zmp_shift_lift_m": round(metrics["max_zmp_shift_lift_m"], 4),
        "lift_min_zmp_margin_m": round(margin, 4),
        "lift_end_zmp_offset_m": round(float(offset[0]), 4),  # x: forward of the reference
        "min_zmp_margin_m": round(metrics["min_zmp_margin_m"], 4),
    }


def table(rows: list[dict[str, Any]]) -> str:
    """Markdown: per scenario and mass, none against augmented_com and their ratio."""
    out = [
        "| scenario | mass [kg] | shift, none [cm] | shift, augmented_com [cm] | ratio | "
        "lift min margin, none / augmented_com [cm] | ZMP - reference at the lift's end, "
        "none / augmented_com [cm] |",
        "|---|---|---|---|---|---|---|",
    ]
    for scenario, mass in sorted({(r["scenario"], r["mass_kg"]) for r in rows}):
        by = {
            r["compensation"]: r for r in rows if (r["scenario"], r["mass_kg"]) == (scenario, mass)
        }
        if {"none", "augmented_com"} - set(by):
            continue
        n, a = by["none"], by["augmented_com"]
        sn, sa = n["max_zmp_shift_lift_m"], a["max_zmp_shift_lift_m"]
        out.append(
            f"| {scenario} | {mass:g} | {100 * sn:.2f} | {100 * sa:.2f} | {sa / sn:.2f} | "
            f"{100 * n['lift_min_zmp_margin_m']:.2f} / {100 * a['lift_min_zmp_margin_m']:.2f} | "
            f"{100 * n['lift_end_zmp_offset_m']:+.2f} / {100 * a['lift_end_zmp_offset_m']:+.2f} |"
        )
    return "\n".join(out)


if __name__ == "__main__":
    *runs, dest = sys.argv[1:]
    rows = [row(Path(r)) for r in runs]
    with open(dest, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=FIELDS)
        writer.writeheader()
        writer.writerows(rows)
    print(table(rows))
    print(f"saved {dest}")
