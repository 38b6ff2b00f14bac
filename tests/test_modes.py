"""The controller's modes (wbc.control.modes): what each grasp and load state means for the
controller, and the one-word mode of the per-tick output."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from wbc.control.controller import CarryController
from wbc.control.filters import FallingLowPass, Unload
from wbc.control.modes import (
    MODES,
    ArmsHeld,
    Carried,
    Grasp,
    LiftRefused,
    Load,
    Mode,
    Modes,
    SettingDown,
    Unloading,
)
from wbc.control.phase_io import Command


@pytest.mark.parametrize(
    ("grasp", "impedance", "squeezing", "holding"),
    [
        (Grasp.FREE, False, False, True),
        (Grasp.CONTACT, True, False, True),
        (Grasp.SQUEEZE, True, True, True),
        (Grasp.OPEN, True, False, False),
    ],
)
def test_the_grasp_mode_sets_the_arms_the_squeeze_and_the_hold(
    grasp: Grasp, impedance: bool, squeezing: bool, holding: bool
) -> None:
    m = Modes(grasp=grasp)
    assert (m.impedance, m.squeezing, m.holding) == (impedance, squeezing, holding)


def test_the_load_states() -> None:
    u = Unload(start=1.0, mass=9.9, load=60.0, duration=1.0)
    assert [s.kind for s in (Carried(), SettingDown(), Unloading(u))] == list(Load)
    assert not Modes().setting_down and Modes().unload is None
    assert Modes(load=SettingDown()).setting_down
    m = Modes(load=Unloading(u))
    assert m.setting_down and m.unload is u


def test_the_mode_in_one_word() -> None:
    assert Modes().mode(walking=False) is Mode.STANDING
    assert Modes(grasp=Grasp.CONTACT).mode(walking=False) is Mode.GRASPING
    assert Modes(grasp=Grasp.SQUEEZE).mode(walking=False) is Mode.HOLDING
    held = Modes(grasp=Grasp.SQUEEZE, arms=ArmsHeld({"arm_left_1_joint": 0.1}))
    assert held.mode(walking=True) is Mode.WALKING
    assert Modes(grasp=Grasp.SQUEEZE, load=SettingDown()).mode(walking=False) is Mode.PLACING
    assert Modes(grasp=Grasp.OPEN, load=SettingDown()).mode(walking=False) is Mode.RELEASED
    refused = Modes(grasp=Grasp.SQUEEZE, refused=LiftRefused(120.0))
    assert refused.mode(walking=False) is Mode.REFUSED
    assert MODES.index(Mode.STANDING) == 0  # the log's `mode` column indexes MODES


def _controller(modes: Modes, time: float = 5.0) -> SimpleNamespace:
    """What CarryController._apply reads for a command of load fields only."""
    return SimpleNamespace(modes=modes, readings=SimpleNamespace(time=time))


def test_the_controller_enters_a_load_state_once_and_keeps_its_filter() -> None:
    c = _controller(Modes())
    CarryController._apply(c, Command(load=Load.SETTING_DOWN))  # type: ignore[arg-type]
    state = c.modes.load
    assert isinstance(state, SettingDown) and state.mass is None
    state.mass = FallingLowPass(2.0, 0.005, 10.0)
    CarryController._apply(c, Command(load=Load.SETTING_DOWN))  # type: ignore[arg-type]
    assert c.modes.load is state  # the same state: its low-pass goes on
    u = Unload(start=5.0, mass=9.9, load=60.0, duration=1.0)
    CarryController._apply(c, Command(load=Load.SETTING_DOWN, unload=u))  # type: ignore[arg-type]
    assert c.modes.unload is u
    CarryController._apply(c, Command(fade_unload=2.0))  # type: ignore[arg-type]
    assert u.compensated_mass(6.0) == pytest.approx(0.5 * 9.9)  # faded from t = 5 s over 2 s
    CarryController._apply(c, Command(load=Load.CARRIED))  # type: ignore[arg-type]
    assert isinstance(c.modes.load, Carried)  # a new place starts afresh


def test_a_refused_lift_is_a_mode_and_a_failure_names_the_phase() -> None:
    c = _controller(Modes(grasp=Grasp.SQUEEZE))
    c.failed, c.phase_name = None, "lift"
    CarryController._apply(c, Command(refuse_lift=140.0))  # type: ignore[arg-type]
    assert c.modes.refused == LiftRefused(140.0) and c.failed is None
    CarryController._apply(c, Command(fail=True))  # type: ignore[arg-type]
    assert c.failed == "lift"
