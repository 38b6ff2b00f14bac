"""Kajita's preview control: the filtered closed loop vs a direct tick-by-tick simulation."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.gait import GaitTiming, PreviewController, build_zmp_reference, plan_footsteps


def _direct(ctrl: PreviewController, ref: np.ndarray, x0: np.ndarray) -> np.ndarray:
    """The preview control law applied one tick at a time (independent of the lfilter form)."""
    n, d = ref.shape
    padded = np.vstack([ref, np.repeat(ref[-1:], len(ctrl.G_d) + 1, axis=0)])
    X = np.zeros((3, d))
    X[0] = x0
    integral = np.zeros(d)
    out = np.empty((n, 3, d))
    for k in range(n):
        out[k] = X
        integral += ctrl.C @ X - ref[k]
        u = -ctrl.G_I * integral - ctrl.G_x @ X - ctrl.G_d @ padded[k + 1 : k + 1 + len(ctrl.G_d)]
        X = ctrl.A @ X + np.outer(ctrl.B, u)
    return out


@pytest.mark.parametrize("dt", [0.001, 0.005, 0.01])
def test_filtered_loop_matches_direct_simulation(dt: float) -> None:
    ctrl = PreviewController(dt=dt, height=0.8)
    ref_poly = build_zmp_reference(plan_footsteps(4, 0.2, turn=0.1), GaitTiming())
    t = np.arange(0.0, ref_poly.duration, dt)
    ref = ref_poly.evaluate(t)
    x0 = ref[0]
    com = ctrl.generate(ref, x0)
    np.testing.assert_allclose(com.states, _direct(ctrl, ref, x0), atol=1e-10)


def test_preview_tracks_the_zmp() -> None:
    ctrl = PreviewController(dt=0.005, height=0.8)
    ref_poly = build_zmp_reference(plan_footsteps(6, 0.25), GaitTiming(transfer="smooth"))
    t = np.arange(0.0, ref_poly.duration, 0.005)
    ref = ref_poly.evaluate(t)
    com = ctrl.generate(ref, ref[0])
    zmp = com.states[:, 0] + ctrl.C[2] * com.states[:, 2]
    err = np.abs(zmp - ref)
    assert err.max() < 5e-3
    np.testing.assert_allclose(com.states[-1, 0], ref[-1], atol=1e-3)  # settles on the final ZMP
    # Between samples the jerk is constant: evaluate() continues the samples exactly.
    pos, vel, acc = com.evaluate(t[1:] - 1e-12)
    np.testing.assert_allclose(acc, com.states[1:, 2], atol=1e-6)
    np.testing.assert_allclose(pos, com.states[1:, 0], atol=1e-9)
    np.testing.assert_allclose(vel, com.states[1:, 1], atol=1e-7)
