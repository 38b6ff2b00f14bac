"""The paper's figures for one run, from its ``log.npz``.

- ``fig6_wrist_forces.png``: wrist forces (tared, world frame, applied to the robot) and the
  squeeze force of each hand (paper Fig. 6);
- ``fig7_zmp_support.png``: measured ZMP against its reference and the support-polygon
  margin over time (Fig. 7);
- ``fig9_walk.png``: CoM, ZMP and footprints seen from above while walking (Fig. 9);
- ``fig10_identification.png``: identified mass and CoG against the truth (Fig. 10).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def _phases(ax: plt.Axes, log: dict[str, np.ndarray], names: list[str]) -> None:
    """Shade alternate phases and label them at the top."""
    t, ph = log["time"], log["phase"].astype(int)
    for k in np.unique(ph):
        sel = t[ph == k]
        if k % 2 == 0 and len(sel):
            ax.axvspan(sel[0], sel[-1], color="0.92", zorder=0)
        if len(sel) and 0 <= k < len(names):
            ax.text(0.5 * (sel[0] + sel[-1]), 1.0, names[k], transform=ax.get_xaxis_transform(),
                    ha="center", va="bottom", fontsize=6, rotation=30)  # fmt: skip


def _finish(fig: Any, axes: Any, log: dict[str, np.ndarray], names: list[str], path: Path) -> None:
    """Phase bands, legends and grids on every axis; save the figure to ``path`` (PNG)."""
    for ax in axes:
        _phases(ax, log, names)
        ax.legend(fontsize=7, loc="upper left")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def fig_wrist_forces(log: dict[str, np.ndarray], names: list[str], path: Path) -> None:
    fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    t = log["time"]
    for side, style in (("left", "-"), ("right", "--")):
        f = log[f"f_{side}_hand"]
        axes[0].plot(t, f[:, 2], style, label=f"{side} f_z")
        axes[0].plot(t, f[:, 1], style, label=f"{side} f_y", alpha=0.6)
        axes[1].plot(t, log[f"squeeze_{side}"], style, label=f"{side} squeeze")
    axes[0].set_ylabel("wrist force [N]")
    axes[1].set_ylabel("squeeze force [N]")
    axes[1].set_xlabel("time [s]")
    _finish(fig, axes, log, names, path)


def fig_zmp_support(log: dict[str, np.ndarray], names: list[str], path: Path) -> None:
    fig, axes = plt.subplots(3, 1, figsize=(8, 6), sharex=True)
    t = log["time"]
    for i, axis in enumerate("xy"):
        axes[i].plot(t, log["zmp"][:, i], label=f"measured ZMP {axis}")
        axes[i].plot(t, log["zmp_ref"][:, i], "--", label=f"reference {axis}")
        axes[i].plot(t, log["com"][:, i], ":", label=f"CoM {axis}")
        axes[i].set_ylabel(f"{axis} [m]")
    axes[2].plot(t, log["zmp_margin"] * 100.0, label="ZMP margin")
    axes[2].axhline(2.0, color="r", lw=0.8, label="2 cm")
    axes[2].set_ylabel("margin [cm]")
    axes[2].set_xlabel("time [s]")
    _finish(fig, axes, log, names, path)


def fig_walk(
    log: dict[str, np.ndarray], names: list[str], path: Path, sole: tuple[float, float]
) -> None:
    walking = [i for i, n in enumerate(names) if n in ("walk", "step_back")]
    sel = np.isin(log["phase"].astype(int), walking)
    if not sel.any():
        sel = np.ones_like(log["time"], dtype=bool)
    fig, ax = plt.subplots(figsize=(8, 4))
    for side, color in (("left", "tab:blue"), ("right", "tab:orange")):
        feet = log[f"{side}_foot"][sel]
        landed = feet[np.r_[True, np.linalg.norm(np.diff(feet, axis=0), axis=1) > 1e-6]]
        for p in landed[landed[:, 2] < 1e-3]:
            ax.add_patch(plt.Rectangle((p[0] - sole[0] / 2, p[1] - sole[1] / 2), sole[0], sole[1],
                                       fill=False, color=color, lw=0.8))  # fmt: skip
    ax.plot(log["com"][sel, 0], log["com"][sel, 1], label="CoM")
    ax.plot(log["zmp"][sel, 0], log["zmp"][sel, 1], lw=0.6, label="measured ZMP")
    ax.plot(log["zmp_ref"][sel, 0], log["zmp_ref"][sel, 1], "--", lw=0.8, label="ZMP reference")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def fig_identification(log: dict[str, np.ndarray], names: list[str], path: Path) -> None:
    fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    t = log["time"]
    axes[0].plot(t, log["mass_estimate"], label="identified mass")
    axes[0].plot(t, log["true_object_mass"], "k--", lw=0.8, label="true mass")
    axes[0].set_ylabel("mass [kg]")
    for i, axis in enumerate("xy"):
        axes[1].plot(t, log["com_estimate"][:, i], label=f"identified CoG {axis}")
        axes[1].plot(t, log["true_object_com"][:, i], "--", lw=0.8, label=f"true CoG {axis}")
    axes[1].set_ylabel("CoG [m]")
    axes[1].set_xlabel("time [s]")
    _finish(fig, axes, log, names, path)


def make_figures(log_path: str | Path, out_dir: str | Path) -> list[Path]:
    """Write the four figures of a run into ``out_dir``; returns their paths."""
    data = np.load(log_path, allow_pickle=False)
    meta = json.loads(str(data["_meta"]))
    log = {k: data[k] for k in data.files if k != "_meta"}
    names = list(meta.get("phases", []))
    sole = tuple(meta.get("sole", (0.2, 0.12)))
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / n for n in ("fig6_wrist_forces.png", "fig7_zmp_support.png",
                               "fig9_walk.png", "fig10_identification.png")]  # fmt: skip
    fig_wrist_forces(log, names, paths[0])
    fig_zmp_support(log, names, paths[1])
    fig_walk(log, names, paths[2], (float(sole[0]), float(sole[1])))
    fig_identification(log, names, paths[3])
    return paths
