"""Frames of a finished run, read from its output folder (``log.npz`` + ``scenario.yaml``).

The log format is :mod:`wbc.sim.log`: one named column per quantity, one row
per logged tick. What the viewer reads (absent optional columns leave the
overlay empty):

========================  ===========================================================
column                    VizFrame field
========================  ===========================================================
``time``, ``q``           ``t``, ``q`` (required; ``q`` in Pinocchio order, (T, nq))
``true_object_position``  box centre; with ``true_object_quat`` (xyzw) its rotation
``com``                   ``com`` (else computed from ``q``)
``com_augmented``         ``com_augmented``; else from ``mass_estimate`` and
                          ``com_estimate`` (the controller's estimate of the object)
``zmp``, ``zmp_ref``      ``zmp_measured``, ``zmp_reference`` ((T, 2) or (T, 3))
``contact_<side>``        feet in the support polygon (else ankle ``f_z`` > 5 % weight)
``f_<sensor>``,           wrenches (``left_wrist`` ... ``right_ankle``; ``f_left_hand``
``tau_<sensor>``          is read for ``left_wrist``)
``phase``                 index into ``_meta["phases"]`` (the phase names)
``<side>_foot``,          frame-task targets: (T, 3) positions, (T, 7) position +
``hand_target_<side>``,   quaternion xyzw, or (T, 16) row-major transforms
``com_target``,
``target_<task>``
``ik_error``,             ``ik`` (the IK panel): role errors (T, k) in
``ik_residual``,          ``LOGGED_ROLES`` order, level residuals (T, L), active hard
``ik_active``,            rows (T, m) text and their count (T,); each role's level
``ik_n_active``           from the phase's stack (the scenario's ``stack`` and
                          overrides, loaded again); a log without ``ik_error``: no panel
========================  ===========================================================

The footstep plan is ``footsteps.json`` in the folder (a list of
``{"side", "position", "yaw"}``) when present, else the footholds found in the
foot targets (where a foot target rests for at least 0.1 s).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import yaml

from wbc.control.carry_ik import LOGGED_ROLES, LOGGED_UNITS, phase_stack
from wbc.errors import ConfigError, WbcError
from wbc.ik import load_stack
from wbc.robot.model import Robot, load_robot
from wbc.robot.world import WorldConfig
from wbc.scenario import Scenario
from wbc.sim.log import load_log
from wbc.viz.frame import SENSORS, Footstep, VizFrame, nearest_rows
from wbc.viz.ik_panel import IKDiagnostics
from wbc.viz.observer import support_polygon

#: Other names of the sensors in logs.
ALIASES = {"left_wrist": "left_hand", "right_wrist": "right_hand"}
#: A foot target that stays within this distance [m] for ``DWELL_S`` is a foothold.
REST_TOL, DWELL_S = 0.005, 0.1


def load_run(run_dir: str | Path) -> tuple[dict[str, Any], dict[str, np.ndarray], dict[str, Any]]:
    """The resolved scenario (dict), the log columns and the log's ``_meta`` of a run folder."""
    run = Path(run_dir)
    log_path, scenario_path = run / "log.npz", run / "scenario.yaml"
    for p in (log_path, scenario_path):
        if not p.is_file():
            raise ConfigError(f"not a run folder: {p} is missing", file=str(run))
    scenario = yaml.safe_load(scenario_path.read_text()) or {}
    columns, meta = load_log(log_path)
    if "q" not in columns or "time" not in columns:
        raise ConfigError(
            "log.npz has no 'q' (robot configuration) or 'time' column: cannot replay",
            file=str(log_path),
            key="q",
            choices=sorted(columns),
        )
    return scenario, columns, meta


def _pose(row: np.ndarray) -> np.ndarray | None:
    row = np.asarray(row, dtype=float)
    if not np.all(np.isfinite(row)):
        return None
    T = np.eye(4)
    if row.size == 16:
        return row.reshape(4, 4)
    T[:3, 3] = row[:3]
    if row.size == 7:
        T[:3, :3] = pin.Quaternion(row[6], *row[3:6]).normalized().matrix()
    return T


def _point(row: np.ndarray | None) -> np.ndarray | None:
    if row is None:
        return None
    row = np.asarray(row, dtype=float)
    if not np.all(np.isfinite(row)):
        return None
    return np.array([row[0], row[1], row[2] if row.size > 2 else 0.0])


def footholds(positions: np.ndarray, times: np.ndarray, side: str) -> list[Footstep]:
    """Where a foot target rests for at least ``DWELL_S`` [s], in order, one step per stay."""
    steps: list[Footstep] = []
    start = 0
    for k in range(1, len(positions) + 1):
        moved = k == len(positions) or np.linalg.norm(positions[k] - positions[start]) > REST_TOL
        if moved:
            if times[k - 1] - times[start] >= DWELL_S and np.all(np.isfinite(positions[start])):
                p = positions[start].copy()
                if not steps or np.linalg.norm(steps[-1].position[:2] - p[:2]) > 2 * REST_TOL:
                    steps.append(Footstep(side, p))
            start = k
    return steps


def _footsteps(run: Path, columns: dict[str, np.ndarray]) -> list[Footstep]:
    plan = run / "footsteps.json"
    if plan.is_file():
        return [
            Footstep(str(s["side"]), np.asarray(s["position"], float), float(s.get("yaw", 0.0)))
            for s in json.loads(plan.read_text())
        ]
    steps: list[Footstep] = []
    for side in ("left", "right"):
        col = columns.get(f"{side}_foot")
        if col is not None and col.ndim == 2:
            steps += footholds(col[:, :3], columns["time"], side)
    return sorted(steps, key=lambda s: float(s.position[0]))


def role_levels(scenario: dict[str, Any], robot: Robot) -> list[dict[str, int]]:
    """Per phase, each task role's priority level (0 highest) in the phase's stack.

    The stacks are loaded again as the run's controller loaded them (``stack``,
    ``controller.stack_override`` and the phase's, the compensation mode); a phase whose
    stack no longer loads (file changed or gone) gets ``{}``: the panel then lists its
    roles without levels.
    """
    try:
        model = Scenario.model_validate(scenario)
    except ValueError:  # pydantic's ValidationError: not a scenario this version reads
        return []
    out: list[dict[str, int]] = []
    for i in range(len(model.phases)):
        choice = phase_stack(model, i)
        try:
            stack = load_stack(
                choice.name,
                robot,
                overrides=choice.override_dict() or None,
                compensation=choice.compensation,
            )
        except (WbcError, OSError, ValueError):
            out.append({})
            continue
        out.append({t.name: k for k, level in enumerate(stack.levels) for t in level})
    return out


def ik_diagnostics(
    cols: dict[str, np.ndarray], k: int, levels: dict[str, int] | None = None
) -> IKDiagnostics | None:
    """Row ``k`` of the ``ik_*`` columns, or None when the log has no ``ik_error``; each
    role's level from ``ik_level`` when the log has it, else from ``levels``."""
    if "ik_error" not in cols:
        return None
    errors = np.asarray(cols["ik_error"][k], dtype=float).reshape(-1)
    n = min(len(errors), len(LOGGED_ROLES))
    residuals = cols.get("ik_residual")
    active = [str(a) for a in cols["ik_active"][k] if str(a)] if "ik_active" in cols else []
    n_active = cols.get("ik_n_active")
    count = float(n_active[k]) if n_active is not None else float(len(active))
    if "ik_level" in cols:  # logged by the run: the stack it solved then (else reloaded)
        row = np.asarray(cols["ik_level"][k], dtype=float).reshape(-1)[:n]
        levels = {
            r: int(lv) for r, lv in zip(LOGGED_ROLES[:n], row, strict=True) if np.isfinite(lv)
        }
    return IKDiagnostics(
        roles=LOGGED_ROLES[:n],
        units=LOGGED_UNITS[:n],
        errors=errors[:n],
        residuals=np.zeros(0) if residuals is None else np.asarray(residuals[k], dtype=float),
        active=active,
        n_active=int(count) if np.isfinite(count) else len(active),
        levels=dict(levels or {}),
    )


def frames_from_run(
    run_dir: str | Path, fps: float | None = 30.0
) -> tuple[Robot, WorldConfig, list[VizFrame]]:
    """The robot, the world and the frames of a run folder, decimated to about ``fps`` [Hz].

    Raises:
        ConfigError: not a run folder, or its log lacks ``time`` / ``q``.
    """
    run = Path(run_dir)
    scenario, cols, meta = load_run(run)
    robot = load_robot(str(scenario.get("robot") or meta.get("robot") or "talos"))
    world = WorldConfig.model_validate(scenario.get("world") or {})
    times = cols["time"]
    rows = nearest_rows(times, fps) if fps is not None else np.arange(len(times))
    phases = [str(p) for p in meta.get("phases", [])]
    plan = _footsteps(run, cols)
    data = robot.new_data()
    weight = robot.mass * 9.81
    targets = {n: n for n in ("left_foot", "right_foot")}
    targets.update(left_hand="hand_target_left", right_hand="hand_target_right")
    targets.update({n[len("target_") :]: n for n in cols if n.startswith("target_")})
    if "com_target" in cols:
        targets["com"] = "com_target"
    levels = role_levels(scenario, robot) if "ik_error" in cols else []
    frames = []
    for k in rows:
        q = cols["q"][k]
        pin.framesForwardKinematics(robot.model, data, q)
        com = _point(cols["com"][k]) if "com" in cols else None
        if com is None:
            com = pin.centerOfMass(robot.model, data, q).copy()
        frame = VizFrame(t=float(times[k]), q=q, com=com, footsteps=plan)
        if "true_object_position" in cols:
            box_row = cols["true_object_position"][k]
            if "true_object_quat" in cols:
                box_row = np.concatenate([box_row, cols["true_object_quat"][k]])
            frame.box_pose = _pose(box_row)
        frame.com_augmented = _point(cols["com_augmented"][k]) if "com_augmented" in cols else None
        if frame.com_augmented is None and "mass_estimate" in cols and "com_estimate" in cols:
            m_o, p_o = float(cols["mass_estimate"][k]), _point(cols["com_estimate"][k])
            if np.isfinite(m_o) and m_o > 0.0 and p_o is not None:
                frame.com_augmented = (robot.mass * com + m_o * p_o) / (robot.mass + m_o)
        frame.zmp_measured = _point(cols["zmp"][k]) if "zmp" in cols else None
        frame.zmp_reference = _point(cols["zmp_ref"][k]) if "zmp_ref" in cols else None
        for sensor in SENSORS:
            name = sensor if f"f_{sensor}" in cols else ALIASES.get(sensor, sensor)
            if f"f_{name}" in cols:
                tau = cols[f"tau_{name}"][k] if f"tau_{name}" in cols else np.zeros(3)
                frame.wrenches[sensor] = np.concatenate([cols[f"f_{name}"][k], tau])
        contacts = []
        for side in ("left", "right"):
            if f"contact_{side}" in cols:
                on = bool(cols[f"contact_{side}"][k] > 0.5)
            elif f"{side}_ankle" in frame.wrenches:
                on = bool(frame.wrenches[f"{side}_ankle"][2] > 0.05 * weight)
            else:
                on = True
            if on:
                contacts.append(side)
        frame.support_polygon = support_polygon(robot, data, contacts)
        i = -1
        if "phase" in cols:
            i = int(cols["phase"][k]) if np.isfinite(cols["phase"][k]) else -1
            frame.phase = phases[i] if 0 <= i < len(phases) else ""
        # after the last phase (settling) the controller keeps the last phase's stack
        stack_levels = levels[min(i, len(levels) - 1)] if i >= 0 and levels else None
        frame.ik = ik_diagnostics(cols, k, stack_levels)
        for name, col in targets.items():
            if col in cols and (T := _pose(cols[col][k])) is not None:
                frame.targets[name] = T
        frames.append(frame)
    return robot, world, frames
