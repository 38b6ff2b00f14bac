"""Every key of the scenario schema does something (issue 16, item 4).

:func:`leaf_keys` walks :class:`~wbc.scenario.model.Scenario` and every model it nests
(lists as ``[]``, mappings as ``{}``, a phase's targets per action that reads them, as
``phases[<action>].targets.<key>``: ``ACTION_TARGETS``), so a field added to the schema is
a new key here. Each key is either

- in :data:`PROBES`: a ``--set`` that changes it, and the run's first control ticks from
  one phase on (``tests/_run_start.py``: the MuJoCo model, the phases, the actuator inputs,
  the pushes, the state) are not the same to the bit as without it; or
- in :data:`READ_LATER`: why its effect does not show in the first ticks (a perception or
  report key, an effect after a contact, a lift-off or a touch-down, work under way in
  another branch), with the modules of ``wbc/`` that read it: each of them must read an
  attribute of that name (``ast``), outside the schema.

A key in neither, or in both, or listed but gone from the schema, fails
:func:`test_every_key_is_covered`. Shipped scenarios write no key at its default
(:func:`test_shipped_scenarios_write_no_default`).
"""

from __future__ import annotations

import ast
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
import yaml
from _run_start import run_start, same
from pydantic import BaseModel

from wbc.paths import data_dir
from wbc.scenario.load import load_scenario
from wbc.scenario.model import (
    ACTION_PHASE_DEFAULTS,
    ACTION_TARGETS,
    Action,
    PhaseConfig,
    PhaseTargets,
    Scenario,
)

WBC = Path(__file__).resolve().parents[1] / "wbc"


def _models(annotation: Any) -> list[type[BaseModel]]:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    return [m for arg in typing.get_args(annotation) for m in _models(arg)]


def _container(annotation: Any) -> str:
    """``[]`` for a list of models, ``{}`` for a mapping to models, ``""`` otherwise."""
    origin = typing.get_origin(annotation)
    if origin is list:
        return "[]"
    if origin is dict:
        return "{}"
    for arg in typing.get_args(annotation):  # X | None
        inner = _container(arg)
        if inner:
            return inner
    return ""


def leaf_keys(model: type[BaseModel] = Scenario, prefix: str = "") -> list[str]:
    """Every leaf key of ``model`` and the models it nests, dotted."""
    keys: list[str] = []
    for name, field in model.model_fields.items():
        if field.exclude:  # ``source``: where the file came from, never written
            continue
        subs = [m for m in _models(field.annotation) if m is not model]
        key = f"{prefix}{name}{_container(field.annotation) if subs else ''}"
        if model is PhaseConfig and name == "targets":
            for target in PhaseTargets.model_fields:
                actions = [a.value for a, read in ACTION_TARGETS.items() if target in read]
                keys += [f"phases[{a}].targets.{target}" for a in actions] or [
                    f"phases[].targets.{target}"  # read by no action: covered by nothing
                ]
            continue
        if subs:
            for sub in subs:
                keys += leaf_keys(sub, key + ".")
        else:  # a value, or a list of conditions of the model itself (``exit.all``)
            keys.append(
                f"{key}{_container(field.annotation)}" if _models(field.annotation) else key
            )
    return keys


@dataclass(frozen=True)
class Probe:
    """Run ``scenario`` with ``base`` from phase ``phase``, then with ``change`` too."""

    change: tuple[str, ...]
    scenario: str = "carry_box"
    phase: str | None = None
    base: tuple[str, ...] = ()


def _p(*change: str, scenario: str = "carry_box", phase: str | None = None,
       base: tuple[str, ...] = ()) -> Probe:  # fmt: skip
    return Probe(change, scenario, phase, base)


S = "stand"
NOISE = ("faults.ft.force_std=5.0",)
PUSH = ("faults.push={force: 300.0, duration: 0.01}",)
PUSHES = ("faults.pushes=[{force: 300.0, duration: 0.01}]",)
STAB = ("controller.stabilizer.enabled=true",)
DCM = ("controller.stabilizer.dcm_gain=0.5",)
DCMI = (*DCM, "controller.stabilizer.dcm_integral_gain=3.0")
LEGS = ("robot_overrides.pd.leg_*={kp: 8000.0, kd: 250.0}",)  # Talos's, as a scenario's
GUARD = ("controller.stabilizer.enabled=true", "controller.stabilizer.foot_damping=true")

PROBES: dict[str, Probe] = {
    "robot": _p("robot=g1", scenario=S),
    "robot_overrides.pd{}.kp": _p("robot_overrides.pd.leg_*.kp=7000.0", base=LEGS),
    "robot_overrides.pd{}.kd": _p("robot_overrides.pd.leg_*.kd=200.0", base=LEGS),
    "robot_overrides.effort_limits": _p("robot_overrides.effort_limits.torso_1_joint=150.0"),
    "world.floor_friction": _p("world.floor_friction=0.8"),
    "world.stands[].size": _p("world.stands.0.size=[0.15, 0.15, 0.3]"),
    "world.stands[].position": _p("world.stands.0.position=[0.46, 0.0, 0.1875]"),
    "world.stands[].yaw": _p("world.stands.0.yaw=0.1"),
    "world.stands[].friction": _p("world.stands.0.friction=0.9"),
    "world.object.size": _p("world.object.size=[0.15, 0.36, 0.25]"),
    "world.object.mass": _p("world.object.mass=12.0"),
    "world.object.com_offset": _p("world.object.com_offset=[0.02, 0.0, 0.0]"),
    "world.object.friction": _p("world.object.friction=0.9"),
    "world.object.position": _p("world.object.position=[0.46, 0.0, 0.5]"),
    "world.object.yaw": _p("world.object.yaw=0.05"),
    "controller.rate_hz": _p("controller.rate_hz=250.0", scenario=S),
    "controller.physics_dt": _p("controller.physics_dt=0.0005", scenario=S),
    "controller.engine": _p("controller.engine=placo", scenario=S),
    "controller.stack_override": _p("controller.stack_override.torso.weight=0.5", scenario=S),
    "controller.stabilizer.enabled": _p(*STAB, scenario=S),
    "controller.stabilizer.zmp_gain": _p(
        "controller.stabilizer.zmp_gain=0.5", scenario=S, base=STAB
    ),
    "controller.stabilizer.cutoff_hz": _p(
        "controller.stabilizer.cutoff_hz=8.0", scenario=S, base=STAB
    ),
    "controller.stabilizer.max_offset": _p(
        "controller.stabilizer.max_offset=0.00001", scenario=S, base=STAB
    ),
    "controller.stabilizer.foot_damping": _p(
        "controller.stabilizer.foot_damping=true", scenario=S, base=STAB
    ),
    "controller.stabilizer.foot_damping_admittance": _p(
        "controller.stabilizer.foot_damping_admittance=0.05", scenario=S, base=GUARD
    ),
    "controller.stabilizer.foot_damping_leak_s": _p(
        "controller.stabilizer.foot_damping_leak_s=0.01", scenario=S, base=GUARD
    ),
    "controller.stabilizer.foot_damping_max_angle": _p(
        "controller.stabilizer.foot_damping_max_angle=0.000001", scenario=S, base=GUARD
    ),
    "controller.stabilizer.foot_damping_max_rate": _p(
        "controller.stabilizer.foot_damping_max_rate=0.0001", scenario=S, base=GUARD
    ),
    "controller.stabilizer.foot_damping_min_force": _p(
        "controller.stabilizer.foot_damping_min_force=5000.0", scenario=S, base=GUARD
    ),
    "controller.stabilizer.foot_damping_cop_margin": _p(
        "controller.stabilizer.foot_damping_cop_margin=0.1", scenario=S, base=GUARD
    ),
    "controller.stabilizer.zmp_split": _p(
        "controller.stabilizer.zmp_split=false", scenario=S, base=GUARD
    ),
    "controller.stabilizer.com_integral_gain": _p(
        "controller.stabilizer.com_integral_gain=0.5", scenario=S, base=STAB
    ),
    "controller.stabilizer.com_integral_max": _p(
        "controller.stabilizer.com_integral_max=0.000001",
        scenario=S,
        base=(*STAB, "controller.stabilizer.com_integral_gain=1.0"),
    ),
    "controller.stabilizer.dcm_gain": _p(*DCM, phase="side_step"),
    "controller.stabilizer.dcm_integral_gain": _p(
        "controller.stabilizer.dcm_integral_gain=3.0", phase="side_step", base=DCM
    ),
    "controller.stabilizer.dcm_integral_leak_s": _p(
        "controller.stabilizer.dcm_integral_leak_s=0.01", phase="side_step", base=DCMI
    ),
    "controller.stabilizer.dcm_integral_max": _p(
        "controller.stabilizer.dcm_integral_max=0.0000000001", phase="side_step", base=DCMI
    ),
    "controller.stabilizer.dcm_cutoff_hz": _p(
        "controller.stabilizer.dcm_cutoff_hz=2.0", phase="side_step", base=DCM
    ),
    "controller.stabilizer.dcm_max_offset": _p(
        "controller.stabilizer.dcm_max_offset=0.000001", phase="side_step", base=DCM
    ),
    "controller.arm_impedance.k_normal": _p(
        "controller.arm_impedance.k_normal=1000.0", phase="approach"
    ),
    "controller.wrist_pitch": _p("controller.wrist_pitch=1.2", phase="squat"),
    "controller.velocity_feedforward": _p("controller.velocity_feedforward=true", scenario=S),
    "controller.gravity_feedforward": _p("controller.gravity_feedforward=true", scenario=S),
    "controller.leg_feedforward_dynamics": _p(
        "controller.leg_feedforward_dynamics=true", phase="side_step"
    ),
    "perception.object_position": _p("perception.object_position=[0.46, 0.0, 0.5]", phase="squat"),
    "perception.object_size": _p("perception.object_size=[0.15, 0.36, 0.25]", phase="squat"),
    "phases[].action": _p("phases.squeeze.action=approach", phase="squeeze"),
    "phases[].stack_override": _p("phases.stand.stack_override.torso.weight=0.5", scenario=S),
    "phases[squat].targets.com_drop": _p("phases.squat.targets.com_drop=0.1", phase="squat"),
    "phases[squat].targets.com_shift": _p("phases.squat.targets.com_shift=0.0", phase="squat"),
    "phases[squat].targets.lean": _p("phases.squat.targets.lean=0.1", phase="squat"),
    "phases[squat].targets.hand_clearance": _p(
        "phases.squat.targets.hand_clearance=0.05", phase="squat"
    ),
    "phases[squat].targets.grasp_offset": _p(
        "phases.squat.targets.grasp_offset=[0.02, 0, 0]", phase="squat"
    ),
    "phases[stand_up].targets.com_drop": _p(
        "phases.stand_up.targets.com_drop=0.05", phase="stand_up"
    ),
    "phases[stand_up].targets.com_shift": _p(
        "phases.stand_up.targets.com_shift=0.02", phase="stand_up"
    ),
    "phases[place].targets.com_drop": _p("phases.place.targets.com_drop=0.1", phase="place"),
    "phases[].duration": _p("phases.squat.duration=2.0", phase="squat"),
    "phases[].exit.timeout": _p("phases.stand.exit.timeout=0.01"),
    "phases[].exit.force_above": _p("phases.stand.exit.force_above=-1.0"),
    "phases[].exit.force_below": _p("phases.stand.exit.force_below=1000.0"),
    "phases[].exit.lifted": _p("phases.stand.exit.lifted=false"),
    "phases[].exit.done": _p("phases.stand.exit.done=false"),
    "phases[].exit.all[]": _p("phases.stand.exit.all=[{timeout: 0.01}]"),
    "phases[].exit.any[]": _p("phases.stand.exit.any=[{timeout: 0.01}]"),
    "phases[].max_duration": _p(
        "phases.stand.max_duration=0.01", base=("phases.stand.exit.lifted=true",)
    ),
    "settle_time": _p("settle_time=1.0", scenario=S, base=("phases.stand.duration=0.01",)),
    "faults.seed": _p("faults.seed=1", scenario=S, base=(*NOISE, *STAB)),
    **{
        f"faults.{where}.{key}": _p(f"faults.{at}.{key}={value}", scenario=S, base=base)
        for where, at, base in (("push", "push", PUSH), ("pushes[]", "pushes.0", PUSHES))
        for key, value in (
            ("body", "pelvis"),
            ("offset", "[0.0, 0.0, 0.1]"),
            ("force", "200.0"),
            ("direction", "left"),
            ("start", "0.01"),
            ("duration", "0.02"),
        )
    },
    "faults.push.phase": _p("faults.push.phase=squat", base=PUSH),
    "faults.pushes[].phase": _p("faults.pushes.0.phase=squat", base=PUSHES),
    "faults.ft.sensors": _p("faults.ft.sensors=[left_ankle_ft]", scenario=S, base=(*NOISE, *STAB)),
    "faults.ft.force_std": _p(*NOISE, scenario=S, base=STAB),
    "faults.ft.torque_std": _p("faults.ft.torque_std=1.0", scenario=S, base=GUARD),
    "faults.ft.force_bias": _p("faults.ft.force_bias=[0, 0, 20.0]", scenario=S, base=STAB),
    "faults.ft.torque_bias": _p("faults.ft.torque_bias=[0, 2.0, 0]", scenario=S, base=GUARD),
    "faults.ft.dropout": _p("faults.ft.dropout=0.5", scenario=S, base=(*NOISE, *STAB)),
    "faults.ft.nan_probability": _p(
        "faults.ft.nan_probability=0.5", scenario=S, base=(*NOISE, *STAB)
    ),
    "faults.ft.inf_probability": _p(
        "faults.ft.inf_probability=0.5", scenario=S, base=(*NOISE, *STAB)
    ),
    "faults.ft.latency": _p("faults.ft.latency=0.01", scenario=S, base=(*NOISE, *STAB)),
    "faults.ft.start": _p("faults.ft.start=0.02", scenario=S, base=(*NOISE, *STAB)),
    "faults.ft.end": _p("faults.ft.end=0.01", scenario=S, base=(*NOISE, *STAB)),
    "faults.joint_velocity_limit": _p("faults.joint_velocity_limit=0.01", phase="squat"),
    "sensor_guard.enabled": _p(
        "sensor_guard.enabled=false", scenario=S, base=(*STAB, "faults.ft.nan_probability=0.5")
    ),
    "sensor_guard.max_force": _p("sensor_guard.max_force=100.0", scenario=S, base=STAB),
    "sensor_guard.max_torque": _p("sensor_guard.max_torque=0.01", scenario=S, base=GUARD),
    # the ankles carry more than 100 N from the first tick: held forever, or a stop there
    "sensor_guard.max_consecutive": _p(
        "sensor_guard.max_consecutive=1", scenario=S, base=("sensor_guard.max_force=100.0",)
    ),
}

LATER_WALK = "a walk target: shapes the plan made at the walk's start (its first ticks hold still)"
LIFT_WORK = "needs the box in the hands and its lift (the hand-over: tests/test_lift_handover.py)"
CONTROL = ("wbc/control/controller.py",)
HANGING = "needs a lifted box in the hands (a phase started alone holds none)"

#: key -> (why the first ticks do not show it, the modules that read it)
READ_LATER: dict[str, tuple[str, tuple[str, ...]]] = {
    "name": (
        "report: names the output folder, the log and the metrics",
        ("wbc/control/runner.py",),
    ),
    "description": ("report: the log's _meta", ("wbc/control/runner.py",)),
    "place_tolerance": ("report: judges the place at the end", ("wbc/control/metrics.py",)),
    "world.stands[].name": (
        "names the MuJoCo body stand_<name> (a push's body)",
        ("wbc/robot/mujoco_world.py",),
    ),
    "phases[].name": (
        "report, and how --set and a push's phase name a phase",
        ("wbc/control/controller.py", "wbc/sim/faults/push.py"),
    ),
    "phases[].exit.task_error.below": (
        "with a task error near it",
        ("wbc/scenario/conditions.py",),
    ),
    "phases[stand_up].targets.carry_reach": (
        "moves the held box (a phase started alone holds none)",
        ("wbc/control/phases.py",),
    ),
    "phases[].stack": (
        "the phase's stack file (probe to do: the other stacks pose no augmented_com)",
        ("wbc/control/carry_ik.py",),
    ),
    "phases[].exit.task_error.task": (
        "which task error the condition reads",
        ("wbc/scenario/conditions.py",),
    ),
    "controller.solver": (
        "the QP backend of a method: cascade stack (no shipped stack is one)",
        ("wbc/control/controller.py",),
    ),
    "controller.weight_blend_s": (
        "at a phase change between different stacks",
        ("wbc/control/controller.py",),
    ),
    "controller.set_down_cutoff_hz": (
        "once the box is being set down (30 % of the place)",
        CONTROL,
    ),
    "controller.compensation_ramp_s": (LIFT_WORK, CONTROL),
    "controller.identified_blend_s": (LIFT_WORK, CONTROL),
    "controller.load_rise_rate": (LIFT_WORK, CONTROL),
    "controller.handover": (LIFT_WORK, ("wbc/control/modes.py",)),
    "controller.handover_force_gain": (LIFT_WORK, CONTROL),
    "controller.arm_torque_pd_scale": ("while the arms squeeze a box", CONTROL),
    "controller.refuse_overload": (
        "at a lift whose load exceeds eq. 11's limit",
        ("wbc/control/phases.py",),
    ),
    "controller.stabilizer.dcm_fade_s": ("as a walk starts and after it", CONTROL),
    "controller.stabilizer.hand_wrench": (HANGING, CONTROL),
    "controller.stabilizer.hand_wrench_cutoff_hz": (HANGING, ("wbc/control/hand_wrench.py",)),
    "controller.stabilizer.hand_wrench_max_offset": (HANGING, ("wbc/control/hand_wrench.py",)),
    "controller.gait_generator": (LATER_WALK, ("wbc/control/phases.py",)),
    "controller.squeeze.safety": ("once the box is identified (adaptive squeeze)", CONTROL),
    "controller.squeeze.friction": ("once the box is identified (adaptive squeeze)", CONTROL),
    "controller.squeeze.pad_radius": ("once the box is identified (adaptive squeeze)", CONTROL),
    "controller.squeeze.max_force": ("once the box is identified (adaptive squeeze)", CONTROL),
    "controller.effort.ratio": ("standing with a lifted box (and the adaptive squeeze)", CONTROL),
    "controller.effort.gain": ("standing with a lifted box", ("wbc/control/effort.py",)),
    "controller.effort.speed": ("standing with a lifted box", ("wbc/control/effort.py",)),
    "controller.effort.max_pull": ("standing with a lifted box", ("wbc/control/effort.py",)),
    "phases[stand].targets.tilt": (
        "holding a lifted box that is being identified",
        ("wbc/control/phases.py",),
    ),
    "phases[approach].targets.contact_force": (
        "when the palms touch the box",
        ("wbc/control/phases.py",),
    ),
    "phases[place].targets.unload_time": ("from the touch-down", ("wbc/control/phases.py",)),
    "phases[place].targets.sink_speed": ("from the touch-down", ("wbc/control/phases.py",)),
    "controller.arm_impedance.d_linear": (
        "needs the box in the hands (a phase started alone holds none)",
        ("wbc/control/arm_impedance.py",),
    ),
    "controller.arm_impedance.d_rot": (
        "needs the box in the hands (a phase started alone holds none)",
        ("wbc/control/arm_impedance.py",),
    ),
    "controller.arm_impedance.k_mid": (
        "needs the box in the hands (a phase started alone holds none)",
        ("wbc/control/arm_impedance.py",),
    ),
    "controller.arm_impedance.k_tangent": (
        "needs the box in the hands (a phase started alone holds none)",
        ("wbc/control/arm_impedance.py",),
    ),
    "controller.arm_impedance.k_tilt": (
        "needs the box in the hands (a phase started alone holds none)",
        ("wbc/control/arm_impedance.py",),
    ),
    "controller.arm_impedance.k_twist": (
        "needs the box in the hands (a phase started alone holds none)",
        ("wbc/control/arm_impedance.py",),
    ),
    "controller.arm_impedance.max_force": (
        "needs the box in the hands (a phase started alone holds none)",
        ("wbc/control/arm_impedance.py",),
    ),
    "controller.arm_impedance.max_moment": (
        "needs the box in the hands (a phase started alone holds none)",
        ("wbc/control/arm_impedance.py",),
    ),
    "controller.arm_torque_joints": (
        "needs the box in the hands (a phase started alone holds none)",
        ("wbc/control/controller.py",),
    ),
    "controller.box_reference_blend_s": (
        "needs the box in the hands (a phase started alone holds none), at the place",
        ("wbc/control/controller.py",),
    ),
    "controller.compensation": ("with a load in the hands", ("wbc/control/controller.py",)),
    "controller.ft.cutoff_hz": (
        "the wrist wrenches' low-pass: needs the palms on the box",
        ("wbc/control/controller.py",),
    ),
    "controller.identification": ("from the lift-off", ("wbc/control/controller.py",)),
    "controller.identify_while_walking": (
        "at the start of a walk with the box held (a phase started alone holds none)",
        ("wbc/control/phases.py",),
    ),
    "controller.ik_hand_speed": (
        "while the arms follow their encoders (grasp impedance, held arms)",
        ("wbc/control/controller.py",),
    ),
    "controller.leg_feedforward": (
        "a statics feed-forward: its first ticks equal the standing posture's PD (to check)",
        ("wbc/control/controller.py",),
    ),
    "controller.leg_feedforward_share": (
        "with leg_feedforward (see there)",
        ("wbc/control/controller.py",),
    ),
    "controller.reanchor": (
        "at the start of a walk or place once the feet have drifted",
        ("wbc/control/controller.py",),
    ),
    "controller.set_down_filter": (
        "once the box is being set down (30 % of the place)",
        ("wbc/control/controller.py",),
    ),
    "controller.squeeze.approach_speed": (
        "the palms move in after the squat (a phase started alone is far from the box)",
        ("wbc/control/phases.py",),
    ),
    "controller.squeeze.force": (
        "needs the palms on the box (a phase started alone holds none)",
        ("wbc/control/controller.py",),
    ),
    "controller.squeeze.gain": (
        "needs the palms on the box (a phase started alone holds none)",
        ("wbc/control/controller.py",),
    ),
    "controller.squeeze.integral_limit": (
        "needs the palms on the box (a phase started alone holds none)",
        ("wbc/control/controller.py",),
    ),
    "controller.squeeze.max_offset": (
        "the palms move in after the squat (a phase started alone is far from the box)",
        ("wbc/control/controller.py",),
    ),
    "controller.squeeze.preload": (
        "needs the palms on the box (a phase started alone holds none)",
        ("wbc/control/controller.py",),
    ),
    "controller.squeeze.ramp_from_contact": (
        "needs the palms on the box (a phase started alone holds none)",
        ("wbc/control/phases.py",),
    ),
    "controller.squeeze.rate": (
        "needs the palms on the box (a phase started alone holds none)",
        ("wbc/control/controller.py",),
    ),
    "controller.walk_arm_position_control": (
        "at the start of a walk with the box held (a phase started alone holds none)",
        ("wbc/control/phases.py",),
    ),
    "faults.ft.dropout_mode": (
        "a dropped reading held or NaN: the sensor guard holds the last good one either way",
        ("wbc/sim/faults/injector.py",),
    ),
    "perception.place_position": (
        "at the place and the walk to it, with the box held",
        ("wbc/control/phases.py",),
    ),
    "phases[lift].targets.lift_from_reference": (
        "needs the box in the hands (a phase started alone holds none)",
        ("wbc/control/phases.py",),
    ),
    "phases[lift].targets.lift_height": (
        "needs the box in the hands (a phase started alone holds none)",
        ("wbc/control/phases.py",),
    ),
    "phases[place].targets.place_depth": (
        "needs the box in the hands (a phase started alone holds none)",
        ("wbc/control/phases.py",),
    ),
    "phases[release].targets.release_distance": (
        "needs the box in the hands (a phase started alone holds none)",
        ("wbc/control/phases.py",),
    ),
    "phases[stand_up].targets.carry_height": (
        "needs the box in the hands (a phase started alone holds none)",
        ("wbc/control/phases.py",),
    ),
    **{
        f"phases[{a.value}].targets.{t}": (
            LATER_WALK,
            ("wbc/control/phases.py",)
            if t in ("goal", "goal_from_place")
            else ("wbc/control/walking.py",),
        )
        for a in (Action.WALK, Action.STEP_BACK)
        for t in ACTION_TARGETS[a]
    },
}


def test_every_key_is_covered():
    """Each leaf key of the schema is probed or explained, once; none listed is gone."""
    keys = leaf_keys()
    assert len(keys) == len(set(keys))
    assert len(keys) > 150  # the walk found the nested models (not vacuous)
    both = set(PROBES) & set(READ_LATER)
    assert not both, f"probed and explained: {sorted(both)}"
    uncovered = sorted(set(keys) - set(PROBES) - set(READ_LATER))
    assert not uncovered, f"keys neither probed nor explained (read nowhere?): {uncovered}"
    gone = sorted((set(PROBES) | set(READ_LATER)) - set(keys))
    assert not gone, f"listed keys the schema no longer has: {gone}"


def test_a_run_start_is_reproducible():
    """The probes compare bit for bit: the same scenario twice gives the same ticks."""
    assert same(run_start("carry_box", phase="squat"), run_start("carry_box", phase="squat"))
    assert same(run_start("stand", NOISE), run_start("stand", NOISE))


@pytest.mark.parametrize("key", sorted(PROBES))
def test_a_probed_key_changes_the_run(key):
    probe = PROBES[key]
    leaf = key.rsplit(".", 1)[-1].strip("[]{}")
    assert any(leaf in c.split("=", 1)[0] for c in probe.change), "the probe sets its key"
    base = run_start(probe.scenario, probe.base, probe.phase)
    changed = run_start(probe.scenario, (*probe.base, *probe.change), probe.phase)
    assert not same(base, changed), f"{key}: {probe.change} changed nothing in the first ticks"


def _attributes_read(path: Path) -> set[str]:
    """Names of the attributes a module reads (``x.name``)."""
    tree = ast.parse(path.read_text())
    return {n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute)}


@pytest.mark.parametrize("key", sorted(READ_LATER))
def test_an_explained_key_is_read(key):
    reason, modules = READ_LATER[key]
    assert reason and modules
    leaf = key.rsplit(".", 1)[-1].strip("[]{}")
    for module in modules:
        assert not module.startswith("wbc/scenario/model"), "read outside the schema"
        path = WBC.parent / module
        assert leaf in _attributes_read(path), f"{key}: {module} reads no .{leaf}"


def _defaults_written(node: Any, model: type[BaseModel], value: BaseModel, key: str) -> list[str]:
    """Keys of the raw mapping ``node`` (validated into ``value``) written at their default."""
    found: list[str] = []
    # a phase's duration, exit and max_duration default to its action's
    action_default = (
        PhaseConfig(name="default", action=value.action) if isinstance(value, PhaseConfig) else None
    )
    for name, raw in node.items():
        field = model.model_fields[name]
        here, sub = getattr(value, name), _models(field.annotation)
        default = (
            getattr(action_default, name)
            if action_default is not None and name in ACTION_PHASE_DEFAULTS.get(value.action, {})
            else field.get_default(call_default_factory=True)
        )
        where = f"{key}.{name}" if key else name
        if sub and isinstance(raw, dict) and isinstance(here, BaseModel):
            # an empty section (``stabilizer: {}``) is the defaults written out, too
            found += _defaults_written(raw, type(here), here, where) if raw else [where]
        elif sub and isinstance(raw, list) and all(isinstance(x, BaseModel) for x in here):
            for i, (r, h) in enumerate(zip(raw, here, strict=True)):
                if isinstance(r, dict):
                    found += _defaults_written(r, type(h), h, f"{where}[{i}]")
        elif not field.is_required() and here == default:
            found.append(where)
    return found


SHIPPED = sorted(p.stem for p in data_dir("scenarios").glob("*.yaml"))


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_scenarios_write_no_default(name):
    """A shipped scenario writes only what differs from the schema's defaults (no empty
    section either: a section left out is its defaults)."""
    raw = yaml.safe_load((data_dir("scenarios") / f"{name}.yaml").read_text())
    written = _defaults_written(raw, Scenario, load_scenario(name), "")
    assert not written, f"{name}.yaml restates defaults: {written}"


def _numbers(node: Any) -> int:
    """How many numbers ``node`` holds (each list element counts; booleans are no numbers)."""
    if isinstance(node, dict):
        return sum(_numbers(v) for v in node.values())
    if isinstance(node, list):
        return sum(_numbers(v) for v in node)
    return int(isinstance(node, int | float) and not isinstance(node, bool))


#: The default mission's numbers outside ``world`` and ``perception`` (issue 17, item 4: the
#: controller's defaults are the behaviour the scenarios ship, so a scenario says what
#: differs about its task, not how to keep the robot up): 53 before, 28 now.
CARRY_BOX_NUMBERS = 35


def test_the_default_mission_says_what_its_task_is():
    raw = yaml.safe_load((data_dir("scenarios") / "carry_box.yaml").read_text())
    assert _numbers({"a": [1, 2.5, True], "b": {"c": 3}}) == 3  # the count counts
    task = {k: v for k, v in raw.items() if k not in ("world", "perception")}
    assert _numbers(task) <= CARRY_BOX_NUMBERS
