"""The identification table of docs/results.md from run folders (one carry_box run each).

for p in "10 0 0 0" "5 0.04 0.04 0.04" ...; do set -- $p
  wbc run carry_box --set world.object.mass=$1 --set "world.object.com_offset=[$2,$3,$4]" \
      --out runs/ident/$1_$2_$3_$4 --quiet
done
python docs/tools/identification_table.py runs/ident/*/ docs/data/identification_carry.csv
"""

from __future__ import annotations

import csv
import json
import sys
from pathlib import Path

import yaml

COLUMNS = (
    "mass_kg", "com_offset_x_m", "com_offset_y_m", "com_offset_z_m", "success", "failed_phase",
    "min_zmp_margin_m", "mass_error_pct", "com_xy_error_m", "com_z_error_m", "mass_std_kg",
    "com_std_x_m", "com_std_y_m", "com_std_z_m", "object_slip_m",
)  # fmt: skip


def row(run: Path) -> dict[str, object]:
    m = json.loads((run / "metrics.json").read_text())
    obj = yaml.safe_load((run / "scenario.yaml").read_text())["world"]["object"]
    std = m.get("com_std_m") or [None, None, None]
    x, y, z = obj["com_offset"]
    return {
        "mass_kg": obj["mass"], "com_offset_x_m": x, "com_offset_y_m": y, "com_offset_z_m": z,
        "success": m["success"], "failed_phase": m.get("failed_phase") or "",
        "min_zmp_margin_m": m["min_zmp_margin_m"], "mass_error_pct": m["mass_error_pct"],
        "com_xy_error_m": m["com_xy_error_m"], "com_z_error_m": m["com_z_error_m"],
        "mass_std_kg": m["mass_std_kg"], "com_std_x_m": std[0], "com_std_y_m": std[1],
        "com_std_z_m": std[2], "object_slip_m": m["object_slip_m"],
    }  # fmt: skip


if __name__ == "__main__":
    *runs, dest = sys.argv[1:]
    with open(dest, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        writer.writeheader()
        for run in runs:
            writer.writerow(row(Path(run)))
    print(f"saved {dest} ({len(runs)} runs)")
