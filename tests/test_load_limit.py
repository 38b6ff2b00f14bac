"""Eq. 11 load limits against the static ZMP shift formula."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.models import (
    GRAVITY,
    ModelError,
    check_lift,
    eq11_load_limit,
    load_limit,
    zmp_from_hand_wrenches,
)
from wbc.models.polygon import rectangle, signed_margin

MASS = 90.0
SUPPORT = np.array([[-0.1, -0.15], [0.15, -0.15], [0.15, 0.15], [-0.1, 0.15]])


def _static_zmp(com: np.ndarray, p_H: np.ndarray, f_z_total: float) -> np.ndarray:
    f_H = np.zeros((len(p_H), 3))
    f_H[:, 2] = f_z_total / len(p_H)
    return zmp_from_hand_wrenches(MASS, com, np.zeros(3), p_H, f_H)


@pytest.mark.parametrize("x_com", [-0.05, 0.0, 0.08])
@pytest.mark.parametrize("x_hand", [0.3, 0.45])
def test_toe_limit_puts_the_zmp_on_the_toe(x_com: float, x_hand: float) -> None:
    com = np.array([x_com, 0.0, 0.9])
    p_H = np.array([[x_hand, 0.2, 1.0], [x_hand, -0.2, 1.0]])
    limit = load_limit(MASS, com, p_H, SUPPORT)
    np.testing.assert_allclose(limit.l_t, 0.15 - x_com, atol=1e-12)
    # eq. 11: M g l_t / (x_H - x_toe)
    expected = eq11_load_limit(MASS, limit.l_t, x_hand - 0.15)
    np.testing.assert_allclose(limit.f_max_toe, expected, rtol=1e-12)
    zmp = _static_zmp(com, p_H, -limit.f_max_toe)
    np.testing.assert_allclose(zmp[0], 0.15, atol=1e-12)
    # 1 % less load keeps the ZMP inside, 1 % more pushes it out.
    assert _static_zmp(com, p_H, -0.99 * limit.f_max_toe)[0] < 0.15
    assert _static_zmp(com, p_H, -1.01 * limit.f_max_toe)[0] > 0.15
    # Heel side: an upward hand force of f_max_heel brings the ZMP to the heel.
    np.testing.assert_allclose(limit.l_h, x_com + 0.1, atol=1e-12)
    np.testing.assert_allclose(_static_zmp(com, p_H, limit.f_max_heel)[0], -0.1, atol=1e-12)


@pytest.mark.parametrize("seed", range(5))
def test_two_dimensional_limit_reaches_the_polygon_edge(seed: int) -> None:
    rng = np.random.default_rng(seed)
    left, right = rectangle([0, 0.1], 0.2, 0.22, 0.12), rectangle([0.1, -0.1], -0.1, 0.22, 0.12)
    poly = np.vstack([left, right])
    com = np.array([0.05, 0.0, 0.9]) + np.array([*rng.normal(0, 0.02, 2), 0.0])
    p_H = rng.uniform([0.3, -0.3, 0.8], [0.5, 0.3, 1.1], (2, 3))
    limit = load_limit(MASS, com, p_H, poly)
    zmp = _static_zmp(com, p_H, -limit.f_max_toe)
    np.testing.assert_allclose(zmp[:2], limit.zmp_at_toe, atol=1e-12)
    from wbc.models.polygon import as_polygon

    assert abs(signed_margin(zmp[:2], as_polygon(poly))) < 1e-12


def test_hands_inside_the_support_never_tip() -> None:
    limit = load_limit(MASS, [0.0, 0.0, 0.9], [[0.05, 0.0, 0.3]], SUPPORT)
    assert limit.f_max_toe == np.inf
    above = load_limit(MASS, [0.0, 0.0, 0.9], [[0.0, 0.0, 1.0]], SUPPORT)
    assert above.f_max_toe == np.inf and above.f_max_heel == pytest.approx(MASS * 9.81)
    assert above.l_t == np.inf


def test_eq11_paper_numbers() -> None:
    # HRP-2, M = 58 kg: 8.5 kg with l_t = 0.1 m needs the hands within 0.67 m of the toe.
    f = eq11_load_limit(58.0, 0.1, 0.3)
    assert f == pytest.approx(58.0 * GRAVITY * 0.1 / 0.3)
    assert eq11_load_limit(58.0, 0.1, -0.1) == np.inf


def test_check_lift() -> None:
    com, p_H = [0.0, 0.0, 0.9], [[0.4, 0.2, 1.0], [0.4, -0.2, 1.0]]
    limit = load_limit(MASS, com, p_H, SUPPORT).f_max_toe
    light = check_lift(0.3 * limit / GRAVITY, MASS, com, p_H, SUPPORT, safety_factor=1.5)
    heavy = check_lift(0.9 * limit / GRAVITY, MASS, com, p_H, SUPPORT, safety_factor=1.5)
    assert light.ok and not heavy.ok
    assert heavy.ratio == pytest.approx(0.9)


def test_com_outside_support_is_an_error() -> None:
    with pytest.raises(ModelError, match="outside"):
        load_limit(MASS, [0.5, 0.0, 0.9], [[0.6, 0, 1]], SUPPORT)
