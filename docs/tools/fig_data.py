"""The data of Figs. 6, 7 and 9 from a run's log: every 20th tick (10 Hz), one CSV per figure.

wbc run carry_box --out runs/carry_box      # runs/carry_box/plots/fig{6,7,9}_*.png
python docs/tools/fig_data.py runs/carry_box docs/data carry_box
cp runs/carry_box/plots/fig6_wrist_forces.png docs/img/fig6_carry_box.png   # and fig7, fig9
"""

from __future__ import annotations

import csv
import json
import sys
from pathlib import Path

import numpy as np

#: per figure, the (csv column, log column, component) it draws (component None: a scalar)
FIGURES: dict[str, list[tuple[str, str, int | None]]] = {
    "fig6": [
        *[
            (f"f_{s}_hand_{a}_n", f"f_{s}_hand", k)
            for s in ("left", "right")
            for k, a in enumerate("xyz")
        ],
        ("squeeze_left_n", "squeeze_left", None),
        ("squeeze_right_n", "squeeze_right", None),
    ],
    "fig7": [
        *[(f"{c}_{a}_m", c, k) for c in ("zmp", "zmp_ref", "com") for k, a in enumerate("xy")],
        ("zmp_margin_m", "zmp_margin", None),
    ],
    "fig9": [
        *[(f"{c}_{a}_m", c, k) for c in ("com", "zmp", "zmp_ref") for k, a in enumerate("xy")],
        *[
            (f"{s}_foot_{a}_m", f"{s}_foot", k)
            for s in ("left", "right")
            for k, a in enumerate("xyz")
        ],
    ],
}


def write(run: Path, out_dir: Path, tag: str, every: int = 20) -> list[Path]:
    paths = []
    with np.load(run / "log.npz") as log:
        names = json.loads(str(log["_meta"]))["phases"]
        ticks = np.arange(0, len(log["time"]), every)
        phase = log["phase"].astype(int)
        for fig, columns in FIGURES.items():
            path = out_dir / f"{fig}_{tag}.csv"
            with open(path, "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(["time_s", "phase", *[c for c, _, _ in columns]])
                for i in ticks:
                    p = phase[i]
                    row: list[object] = [round(float(log["time"][i]), 4),
                                         names[p] if 0 <= p < len(names) else "-"]  # fmt: skip
                    for _, col, k in columns:
                        v = log[col][i] if k is None else log[col][i][k]
                        row.append(f"{float(v):.6g}")
                    w.writerow(row)
            paths.append(path)
    return paths


if __name__ == "__main__":
    for p in write(Path(sys.argv[1]), Path(sys.argv[2]), sys.argv[3]):
        print(p)
