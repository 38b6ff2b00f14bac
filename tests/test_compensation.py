"""Waist shift (eqs. 12, 13) and augmented-CoM compensation."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.models import (
    GRAVITY,
    Compensation,
    WaistShiftCompensator,
    augmented_com,
    robot_com_target,
    waist_shift,
    zmp_from_hand_wrenches,
)

MASS = 90.0


@pytest.mark.parametrize("m_o", [2.0, 8.5, 20.0])
def test_shift_restores_the_zmp_when_the_com_moves_by_it(m_o: float) -> None:
    """Eq. 12 is exact (static) if the whole-body CoM moves by the shift and the hands do not."""
    com = np.array([0.01, -0.01, 0.85])
    p_H = np.array([[0.4, 0.2, 1.0], [0.42, -0.2, 1.0]])
    f_H = np.array([[0.0, -6.0, -m_o * GRAVITY / 2], [0.0, 6.0, -m_o * GRAVITY / 2]])
    zmp_ref = com[:2]
    shift = waist_shift(zmp_ref, MASS, p_H, f_H)
    assert shift[0] < 0  # lean back against a load in front
    zmp = zmp_from_hand_wrenches(MASS, com + shift, np.zeros(3), p_H, f_H)
    np.testing.assert_allclose(zmp[:2], zmp_ref, atol=1e-12)


def test_compensator_filters_and_clamps() -> None:
    p_H = [[0.4, 0.2, 1.0], [0.4, -0.2, 1.0]]
    f_H = [[0, 0, -40.0], [0, 0, -40.0]]
    comp = WaistShiftCompensator(MASS, dt=0.002, cutoff=2.0)
    comp.update([0, 0], p_H, np.zeros((2, 3)))
    first = comp.update([0, 0], p_H, f_H)
    target = waist_shift([0, 0], MASS, p_H, f_H)
    assert 0 < abs(first[0]) < 0.05 * abs(target[0])  # a step is filtered
    for _ in range(2000):  # 4 s >> 1 / (2 pi 2 Hz)
        out = comp.update([0, 0], p_H, f_H)
    np.testing.assert_allclose(out, target, atol=1e-9)
    clamped = WaistShiftCompensator(MASS, dt=0.002, cutoff=None, max_offset=0.01)
    assert np.linalg.norm(clamped.update([0, 0], p_H, f_H)) == pytest.approx(0.01)
    assert out.shape == (3,)


@pytest.mark.parametrize("moves", [False, True])
def test_robot_com_target_puts_augmented_com_on_target(moves: bool) -> None:
    com, p_o, m_o = np.array([0.02, 0.0, 0.85]), np.array([0.45, 0.05, 1.0]), 10.0
    target = np.array([0.03, -0.01])
    new_com = robot_com_target(target, com, MASS, m_o, p_o, object_moves_with_com=moves)
    new_p_o = p_o + (new_com - com) if moves else p_o
    np.testing.assert_allclose(augmented_com(new_com, MASS, m_o, new_p_o)[:2], target, atol=1e-12)
    assert new_com[2] == com[2]


def test_augmented_com_reduces_to_robot_com() -> None:
    com = np.array([0.1, 0.2, 0.8])
    np.testing.assert_allclose(augmented_com(com, MASS, 0.0, [1.0, 1.0, 1.0]), com)


def test_compensation_enum_values() -> None:
    assert {c.value for c in Compensation} == {"none", "waist_shift", "augmented_com"}
    assert Compensation("waist_shift") is Compensation.WAIST_SHIFT
