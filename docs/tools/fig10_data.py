"""Fig. 10's data from a run's log: every 20th tick while the box is held (lifted).

wbc run carry_box --out runs/carry_box          # runs/carry_box/plots/fig10_identification.png
python docs/tools/fig10_data.py runs/carry_box docs/data/fig10_carry_box.csv
cp runs/carry_box/plots/fig10_identification.png docs/img/fig10_carry_box.png
"""

from __future__ import annotations

import csv
import json
import sys
from pathlib import Path

import numpy as np

AXES = ("x", "y", "z")
#: (csv prefix, log column) of the grasp-frame CoG estimate, its std and the truth
COLUMNS = (
    ("com_grasp", "com_grasp_estimate"),
    ("com_grasp_std", "com_grasp_std"),
    ("true_com_grasp", "true_com_grasp"),
)


def rows(run: Path, every: int = 20) -> list[dict[str, object]]:
    with np.load(run / "log.npz") as log:
        names = json.loads(str(log["_meta"]))["phases"]
        held = np.flatnonzero(log["lifted"].astype(bool))[::every]
        out = []
        for i in held:
            r: dict[str, object] = {
                "time_s": round(float(log["time"][i]), 4),
                "phase": names[int(log["phase"][i])] if 0 <= log["phase"][i] < len(names) else "-",
                "mass_kg": float(log["mass_estimate"][i]),
                "mass_std_kg": float(log["mass_std"][i]),
                "true_mass_kg": float(log["true_object_mass"][i]),
            }
            for key, col in COLUMNS:
                for k, a in enumerate(AXES):
                    r[f"{key}_{a}_m"] = float(log[col][i][k])
            r["grasp_pitch_rad"] = float(log["grasp_pitch"][i])
            out.append(r)
        return out


if __name__ == "__main__":
    run, dest = Path(sys.argv[1]), Path(sys.argv[2])
    data = rows(run)
    with open(dest, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(data[0]))
        writer.writeheader()
        for r in data:
            writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    print(f"saved {dest} ({len(data)} rows)")
