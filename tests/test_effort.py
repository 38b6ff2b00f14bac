"""The held box brought in while the standing posture overloads a joint (wbc.control.effort)."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.control.effort import EffortFit
from wbc.control.statics import standing_torques
from wbc.robot.model import load_robot
from wbc.scenario.model import EffortConfig


@pytest.fixture(scope="module")
def talos():
    return load_robot("talos")


def _load(mass: float) -> dict[str, np.ndarray]:
    """A box of ``mass`` [kg] hanging from both hands: its weight split between them [N]."""
    return {s: np.array([0.0, 0.0, -0.5 * 9.81 * mass]) for s in ("left", "right")}


def test_load_share_is_the_worst_joint(talos):
    """The share is max |tau_j| / limit_j of the inverse statics, and names that joint."""
    fit = EffortFit(talos, EffortConfig(), 0.8, 0.005)
    q = talos.q_nominal
    share, joint = fit.load_share(q, 0.5, _load(10.0))
    tau = standing_torques(talos, talos.model.createData(), q, 0.5, _load(10.0))
    ratios = np.abs(tau) / talos.effort_limits
    assert share == pytest.approx(float(ratios.max()))
    assert joint == talos.joint_names[int(np.argmax(ratios))]
    # a heavier box asks more of the most loaded joint
    assert fit.load_share(q, 0.5, _load(40.0))[0] > share


def test_step_pulls_only_above_the_ratio_and_within_bounds(talos):
    """The share a step measures is the worst of the standing split and each single
    support (the walk to come: one sole carries the robot and the box)."""
    cfg = EffortConfig(gain=100.0, speed=0.04, max_pull=0.01)
    q = talos.q_nominal
    fit = EffortFit(talos, cfg, 1.0, 0.005)
    standing = fit.load_share(q, 0.5, _load(10.0))[0]
    share = max(fit.load_share(q, s, _load(10.0))[0] for s in (0.5, 1.0, 0.0))
    assert share > standing  # a single support asks more than the two soles
    below = EffortFit(talos, cfg, share + 0.01, 0.005)
    assert below.step(q, 0.5, _load(10.0)) == 0.0 and below.pulled == 0.0
    above = EffortFit(talos, cfg, share - 0.01, 0.005)
    steps = [above.step(q, 0.5, _load(10.0)) for _ in range(100)]
    assert steps[0] == pytest.approx(0.04 * 0.005)  # min(gain * excess, speed) * dt
    assert above.pulled == pytest.approx(0.01)  # never beyond max_pull
    assert steps[-1] == 0.0
    off = EffortFit(talos, cfg, 0.0, 0.005)  # ratio 0: off
    assert off.step(q, 0.5, _load(100.0)) == 0.0


def test_squeeze_bound_loads_the_arms_to_the_ratio(talos):
    """At the bound the most loaded joint asks for exactly the ratio of its limit; off: inf."""
    q = talos.q_nominal
    # palm normals into the box: the left hand (+y) pushes towards -y, the right towards +y
    normals = {"left": np.array([0.0, -1.0, 0.0]), "right": np.array([0.0, 1.0, 0.0])}
    load = _load(10.0)
    fit = EffortFit(talos, EffortConfig(), 0.8, 0.005)
    f = fit.squeeze_bound(q, 0.5, load, normals)
    assert 0.0 < f < float("inf")
    squeezed = {s: load[s] - f * normals[s] for s in load}
    tau = standing_torques(talos, talos.model.createData(), q, 0.5, squeezed)
    arms = [i for i, n in enumerate(talos.joint_names) if n.startswith("arm_")]
    assert float(np.max(np.abs(tau[arms]) / talos.effort_limits[arms])) == pytest.approx(0.8)
    assert EffortFit(talos, EffortConfig(), 0.0, 0.005).squeeze_bound(q, 0.5, load, normals) == (
        float("inf")
    )
