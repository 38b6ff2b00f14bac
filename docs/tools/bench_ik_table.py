"""Print the markdown table of docs/results.md "The IK's speed" from `wbc bench ik` JSONs.

Usage: python docs/tools/bench_ik_table.py docs/data/bench_ik_talos.json docs/data/bench_ik_g1.json
"""

from __future__ import annotations

import json
import sys

ROWS = [  # (engine, solver, mode) shown; the JSONs hold every backend
    ("placo", "placo", "hard+soft"),
    ("wbc", "daqp-hqp", "hierarchical"),
    ("wbc", "proxqp", "cascade"),
    ("wbc", "daqp", "cascade"),
    ("wbc", "daqp", "qp"),
    ("wbc", "proxqp", "qp"),
    ("wbc", "quadprog", "qp"),
    ("pink", "proxqp", "weighted"),
]


def main(paths: list[str]) -> None:
    print(
        "| robot | engine | solver, mode | median [us] | p90 [us] | / placo | cpu [us] "
        "| cpu / placo | CoM rms [mm] | hands rms [mm] |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for path in paths:
        data = json.load(open(path))
        rows = {(e["name"], e["solver"], e["mode"]): e for e in data["engines"]}
        for key in ROWS:
            e = rows.get(key)
            if e is None or e["median_us"] is None:
                continue
            print(
                f"| {data['robot']} | {e['name']} | {e['solver']}, {e['mode']} "
                f"| {e['median_us']:.0f} | {e['p90_us']:.0f} | {e['ratio_to_placo']:.2f} "
                f"| {e['median_cpu_us']:.0f} | {e['cpu_ratio_to_placo']:.2f} "
                f"| {e['com_rms_mm']:.2f} | {e['hands_rms_mm']:.2f} |"
            )


if __name__ == "__main__":
    main(sys.argv[1:])
