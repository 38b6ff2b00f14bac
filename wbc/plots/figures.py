"""The paper's figures for one run, from its ``log.npz``.

- ``fig6_wrist_forces.png``: wrist forces (tared, world frame, applied to the robot) and the
  squeeze force of each hand (paper Fig. 6);
- ``fig7_zmp_support.png``: measured ZMP against its reference and the support-polygon
  margin over time (Fig. 7);
- ``fig9_walk.png``: CoM, ZMP and footprints seen from above while walking (Fig. 9);
- ``fig10_identification.png``: identified mass and CoG converging, each with its 2-sigma
  band and the true value, the CoG in the grasp frame it is identified in, and the tilt of
  the grasp (Fig. 10).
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
    lo, hi = ax.get_xlim()
    for k in np.unique(ph):
        sel = t[ph == k]
        if k % 2 == 0 and len(sel):
            ax.axvspan(sel[0], sel[-1], color="0.92", zorder=0)
        # labelled only if in view: drawn outside the axes, a label lands on its neighbours
        if len(sel) and 0 <= k < len(names) and lo <= 0.5 * (sel[0] + sel[-1]) <= hi:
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


def _band(ax: plt.Axes, t: np.ndarray, value: np.ndarray, std: np.ndarray, label: str) -> None:
    """An estimate with its 2-sigma band (where the std is finite)."""
    (line,) = ax.plot(t, value, label=label)
    ok = np.isfinite(value) & np.isfinite(std)
    ax.fill_between(t, value - 2.0 * std, value + 2.0 * std, where=ok, color=line.get_color(),
                    alpha=0.25, lw=0, label="±2σ")  # fmt: skip


def _zoom(ax: plt.Axes, *curves: np.ndarray, pad: float) -> None:
    """Y limits around the finite values of ``curves`` (the first seconds of an estimate
    span metres and would hide its convergence), at least ``pad`` either side."""
    v = np.concatenate([np.asarray(c, dtype=float).ravel() for c in curves])
    v = v[np.isfinite(v)]
    if len(v):
        lo, hi = np.percentile(v, [2, 98])
        ax.set_ylim(lo - pad, hi + pad)


def _identification_column(
    axes: Any, log: dict[str, np.ndarray], sel: np.ndarray, grasp: bool
) -> None:
    """One column of Fig. 10: the ticks ``sel`` of the mass and the CoG estimates."""
    t = log["time"]
    ts = t[sel]
    m, m_std = log["mass_estimate"][sel], log.get("mass_std", np.full_like(t, np.nan))[sel]
    _band(axes[0], ts, m, m_std, "identified mass")
    axes[0].plot(ts, log["true_object_mass"][sel], "k--", lw=0.8, label="true mass")
    _zoom(axes[0], log["true_object_mass"][sel], m[len(m) // 4 :], pad=0.2)
    axes[0].set_ylabel("mass [kg]")
    if not grasp:  # a log from before the grasp-frame columns: world frame, as it was
        for i, axis in enumerate("xy"):
            axes[1].plot(ts, log["com_estimate"][sel, i], label=f"identified CoG {axis}")
            axes[1].plot(ts, log["true_object_com"][sel, i], "--", lw=0.8,
                         label=f"true CoG {axis}")  # fmt: skip
        axes[1].set_ylabel("CoG (world) [m]")
    else:
        est, std = log["com_grasp_estimate"][sel], log["com_grasp_std"][sel]
        true = log["true_com_grasp"][sel]
        for i, axis in enumerate("xyz"):
            ax = axes[1 + i]
            _band(ax, ts, 100.0 * est[:, i], 100.0 * std[:, i], f"identified CoG {axis}")
            ax.plot(ts, 100.0 * true[:, i], "k--", lw=0.8, label=f"true CoG {axis}")
            _zoom(ax, 100.0 * true[:, i], 100.0 * est[len(est) // 4 :, i], pad=1.0)
            ax.set_ylabel(f"{axis}, grasp frame [cm]")
        if "grasp_pitch" in log:
            axes[4].plot(ts, np.degrees(log["grasp_pitch"][sel]), label="grasp pitch")
            axes[4].set_ylabel("tilt [deg]")
    axes[-1].set_xlabel("time [s]")
    axes[-1].set_xlim(ts[0], ts[-1])


def fig_identification(log: dict[str, np.ndarray], names: list[str], path: Path) -> None:
    """Mass and CoG estimates over time, each with its 2-sigma band and the true value, in
    the frame the estimate lives in: the CoG in the grasp frame (origin the grasp points'
    midpoint, axes turning with the hands; the truth brought into it each tick). Left:
    every tick the box is held (the truth in the grasp frame finite); right: the same from
    the lift to the end of the ``hold`` phase (where the estimate converges; frozen after)."""
    t = log["time"]
    grasp = "com_grasp_estimate" in log and "true_com_grasp" in log
    rows = 5 if grasp else 2
    fig, axes = plt.subplots(rows, 2, figsize=(14, 2.2 * rows + 1), sharex="col")
    sel = np.isfinite(log["mass_estimate"])
    if grasp:
        sel &= np.isfinite(log["true_com_grasp"]).all(axis=1)
    if not sel.any():
        sel = np.ones_like(t, dtype=bool)
    _identification_column(axes[:, 0], log, sel, grasp)
    zoom = sel.copy()
    if "hold" in names:
        zoom &= log["phase"].astype(int) <= names.index("hold")
    _identification_column(axes[:, 1], log, zoom if zoom.any() else sel, grasp)
    _finish(fig, axes.ravel(), log, names, path)


def make_figures(log_path: str | Path, out_dir: str | Path) -> list[Path]:
    """Write the four figures of a run into ``out_dir``; returns their paths (none for a
    log without a tick: a run stopped at its first tick has nothing to plot)."""
    data = np.load(log_path, allow_pickle=False)
    meta = json.loads(str(data["_meta"]))
    log = {k: data[k] for k in data.files if k != "_meta"}
    if "time" not in log or not len(log["time"]):
        return []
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
