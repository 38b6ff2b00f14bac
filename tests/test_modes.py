"""The controller's modes (wbc.control.modes): what each grasp and load state means for the
controller, and the one-word mode of the per-tick output."""

from __future__ import annotations

import pytest

from wbc.control.filters import Unload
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
