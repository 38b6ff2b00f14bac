"""Hand-built phase views (:class:`wbc.control.phase_io.PhaseView`) for testing the phase
behaviours without a robot or a simulation: a Talos-sized body standing at the origin,
feet 0.2 m apart, heading +x."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from wbc.control.phase_io import Body, Estimates, PhaseView
from wbc.control.references import References
from wbc.control.squeeze import SqueezeGains
from wbc.robot.config import GaitConfig, SqueezeDefaults
from wbc.scenario.model import Action, ControllerConfig, PhaseConfig, PhaseTargets

COM = np.array([0.0, 0.0, 0.85])  # [m] nominal CoM
HANDS = {"left": np.array([0.3, 0.25, 0.8]), "right": np.array([0.3, -0.25, 0.8])}


def sole(x: float, y: float, z: float = 0.0, yaw: float = 0.0) -> np.ndarray:
    """A sole pose, homogeneous (4, 4), at ``(x, y, z)`` [m] turned by ``yaw`` [rad]."""
    c, s = np.cos(yaw), np.sin(yaw)
    T = np.eye(4)
    T[:3, :3] = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
    T[:3, 3] = [x, y, z]
    return T


def references(**changes: Any) -> References:
    """Standing references: feet at y = +-0.1 m, CoM over their midpoint, hands free."""
    r = References(
        feet={"left": sole(0.0, 0.1), "right": sole(0.0, -0.1)},
        balance_xy=np.zeros(2),
        com_z=float(COM[2]),
        zmp_ref=np.zeros(2),
        hand_free={s: p.copy() for s, p in HANDS.items()},
    )
    return dataclasses.replace(r, **changes)


def holding(
    box: np.ndarray | list[float], half_width: float = 0.2, gap: float = 0.0, **changes: Any
) -> References:
    """References holding a box centred at ``box`` [m] (palms ``half_width`` [m] off it)."""
    r = references(**changes)
    r.hands_active, r.box_center, r.half_width = True, np.asarray(box, dtype=float), half_width
    r.gap = {"left": gap, "right": gap}
    return r


def estimates(**changes: Any) -> Estimates:
    """Nothing held, nothing squeezed (override any field)."""
    e = Estimates(
        lifted=False, identifying=False, load=0.0, object_mass=0.0,
        object_com=np.array([0.4, 0.0, 0.8]), squeeze={"left": 0.0, "right": 0.0},
    )  # fmt: skip
    return dataclasses.replace(e, **changes)


BODY = Body(
    mass=90.0,
    com_nominal=COM,
    hand_nominal=HANDS,
    support_nominal=np.zeros(2),
    palm_axis_local={"left": np.array([0.0, -1.0, 0.0]), "right": np.array([0.0, 1.0, 0.0])},
    palm_depth=0.02,
    gait=GaitConfig(),
    sole=(0.2, 0.1),
)


def view(
    action: Action,
    t: float = 0.0,
    duration: float | None = 2.0,
    targets: dict[str, Any] | None = None,
    controller: dict[str, Any] | None = None,
    **changes: Any,
) -> PhaseView:
    """A view of a phase of ``action``, ``t`` [s] in; ``targets`` and ``controller`` set
    fields of the phase's targets and the controller settings; ``changes`` the view's."""
    phase = PhaseConfig(name=action.value, action=action, duration=duration,
                        targets=PhaseTargets(**(targets or {})))  # fmt: skip
    ik_hands = {}
    for s, p in HANDS.items():
        T = np.eye(4)
        T[:3, 3] = p
        ik_hands[s] = T
    config = ControllerConfig(**(controller or {}))
    fields: dict[str, Any] = dict(
        phase=phase,
        controller=config,
        squeeze=SqueezeGains.of(config.squeeze, SqueezeDefaults()),
        t=t,
        dt=0.005,
        time=10.0 + t,
        refs=references(),
        estimates=estimates(),
        body=BODY,
        palm_midpoint=0.5 * (HANDS["left"] + HANDS["right"]),
        ik_hands=ik_hands,
        wrist_axis=np.array([-np.cos(0.5), 0.0, np.sin(0.5)]),
    )
    fields.update(changes)
    return PhaseView(**fields)


def at(v: PhaseView, t: float, **changes: Any) -> PhaseView:
    """The same view ``t`` [s] into the phase (and other fields changed)."""
    return dataclasses.replace(v, t=t, time=10.0 + t, **changes)
