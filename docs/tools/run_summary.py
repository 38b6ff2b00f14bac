"""Summary of a run folder for docs/data: its key metrics and each phase's least ZMP margin.

wbc run carry_box --out runs/carry_box
python docs/tools/run_summary.py runs/carry_box docs/data/carry_box.json
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

KEYS = (
    "success", "failed_phase", "failure_reason", "fell", "compensation", "mass_error_pct",
    "com_xy_error_m", "com_z_error_m", "min_zmp_margin_m", "max_zmp_shift_lift_m",
    "walked_distance_m", "place_error_m", "object_slip_m", "squeeze_force_n", "solve_time_us",
    "sim_time_s", "wall_time_s", "realtime_factor", "qp_failures",
)  # fmt: skip


def summary(run: Path) -> dict[str, object]:
    metrics = json.loads((run / "metrics.json").read_text())
    with np.load(run / "log.npz") as log:
        phases = json.loads(str(log["_meta"]))["phases"]
        margins = {
            name: float(np.nanmin(log["zmp_margin"][log["phase"] == i]))
            for i, name in enumerate(phases)
            if (log["phase"] == i).any()
        }
    out: dict[str, object] = {k: metrics.get(k) for k in KEYS}
    out["min_zmp_margin_by_phase_m"] = margins
    return out


if __name__ == "__main__":
    run, dest = Path(sys.argv[1]), Path(sys.argv[2])
    dest.write_text(json.dumps(summary(run), indent=1) + "\n")
    print(f"saved {dest}")
