"""The "Balance feedback" tables of docs/results.md from their data in docs/data/.

python docs/tools/balance_table.py            # prints both tables (Markdown)

Each run's summary is docs/data/balance_<variant>.json (``docs/tools/run_summary.py``); each
sweep's table docs/data/sweep_balance_<variant>.csv (``wbc sweep``'s sweep.csv). The
variants, their ``--set`` and their order are :data:`VARIANTS`.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

DATA = Path(__file__).resolve().parents[1] / "data"
S = "controller.stabilizer."

#: variant -> (label, --set overrides of `wbc run carry_box`)
VARIANTS: dict[str, tuple[str, tuple[str, ...]]] = {
    "default": ("shipped: DCM feedback (P, 1 m/m)", ()),
    "no_dcm": ("DCM feedback off", (f"{S}dcm_gain=0",)),
    "int15": ("+ DCM integral 1.5 /s", (f"{S}dcm_integral_gain=1.5",)),
    "int6": ("+ DCM integral 6 /s (HRP-2's k_i)", (f"{S}dcm_integral_gain=6",)),
    "hw": ("+ hand wrenches (0.1 Hz)", (f"{S}hand_wrench=true",)),
    "hw05": (
        "+ hand wrenches (0.5 Hz)",
        (f"{S}hand_wrench=true", f"{S}hand_wrench_cutoff_hz=0.5"),
    ),
    "fd": ("+ foot damping (split)", (f"{S}foot_damping=true",)),
    "fd_nosplit": ("+ foot damping, no split", (f"{S}foot_damping=true", f"{S}zmp_split=false")),
    "fd01": (
        "+ foot damping 0.01, 0.05 rad",
        (
            f"{S}foot_damping=true",
            f"{S}foot_damping_admittance=0.01",
            f"{S}foot_damping_max_angle=0.05",
        ),
    ),
    "all": (
        "all on",
        (f"{S}dcm_integral_gain=1.5", f"{S}hand_wrench=true", f"{S}foot_damping=true"),
    ),
    "all_no_int": (
        "all on but the DCM integral",
        (f"{S}hand_wrench=true", f"{S}foot_damping=true"),
    ),
    "all_no_hw": (
        "all on but the hand wrenches",
        (f"{S}dcm_integral_gain=1.5", f"{S}foot_damping=true"),
    ),
    "all_no_split": (
        "all on but the split",
        (
            f"{S}dcm_integral_gain=1.5",
            f"{S}hand_wrench=true",
            f"{S}foot_damping=true",
            f"{S}zmp_split=false",
        ),
    ),
    "all_no_fd": (
        "all on but foot damping",
        (f"{S}dcm_integral_gain=1.5", f"{S}hand_wrench=true"),
    ),
}

PHASES = (
    "stand", "squat", "approach", "squeeze", "lift", "stand_up", "hold", "side_step", "walk",
    "adjust", "place", "release", "step_back",
)  # fmt: skip


def _cm(value: float | None) -> str:
    return "-" if value is None else f"{100.0 * value:.2f}"


def _summary(variant: str) -> dict | None:
    path = DATA / ("carry_box.json" if variant == "default" else f"balance_{variant}.json")
    if variant == "no_dcm":
        path = DATA / "carry_box_no_dcm.json"
    return json.loads(path.read_text()) if path.exists() else None


def margins_table() -> str:
    head = "| variant | " + " | ".join(PHASES) + " | min | success |"
    rows = [head, "|" + "---|" * (len(PHASES) + 3)]
    for variant, (label, _) in VARIANTS.items():
        d = _summary(variant)
        if d is None:
            continue
        by_phase = d["min_zmp_margin_by_phase_m"]
        cells = [_cm(by_phase.get(p)) for p in PHASES]
        fail = "" if d["success"] else f" (fails: {d['failed_phase']})"
        ok = "yes" if d["success"] else "no"
        rows.append(
            f"| {label} | "
            + " | ".join(cells)
            + f" | **{_cm(d['min_zmp_margin_m'])}** | {ok}{fail} |"
        )
    return "\n".join(rows)


def _sweep(variant: str) -> list[dict[str, str]] | None:
    if variant == "default":  # the 6 points of the reference 12-run sweep
        rows = list(csv.DictReader((DATA / "sweep_carry_mass.csv").open()))
        return [
            r for r in rows
            if r["world.object.mass"] in ("0", "10", "15")
            and r["world.object.com_offset.0"] in ("-0.04", "0.04")
        ]  # fmt: skip
    path = DATA / f"sweep_balance_{variant}.csv"
    return list(csv.DictReader(path.open())) if path.exists() else None


def sweep_table() -> str:
    rows = [
        "| variant | success | least ZMP margin [cm] per run (mass kg / CoG x cm) |",
        "|---|---|---|",
    ]
    for variant, (label, _) in VARIANTS.items():
        runs = _sweep(variant)
        if not runs:
            continue
        runs.sort(
            key=lambda r: (float(r["world.object.mass"]), float(r["world.object.com_offset.0"]))
        )
        ok = sum(r["success"] == "true" for r in runs)
        cells = []
        for r in runs:
            m = r["min_zmp_margin_m"]
            margin = _cm(float(m)) if m not in ("", None) else "-"
            flag = "" if r["success"] == "true" else " fail"
            x = 100.0 * float(r["world.object.com_offset.0"])
            cells.append(f"{float(r['world.object.mass']):.0f}/{x:+.0f}: {margin}{flag}")
        rows.append(f"| {label} | {ok} of {len(runs)} | " + ", ".join(cells) + " |")
    return "\n".join(rows)


if __name__ == "__main__":
    print(margins_table())
    print()
    print(sweep_table())
