"""How far each arm is from its full reach at the end of a run's squeeze (docs/results.md,
"The lift: compensation against none").

The distance from the shoulder (``arm_<side>_2_joint``) to the grasp point at the logged
configuration, against its largest value over the elbow's range with the other joints as
they are: the slack [mm] is how far the body may still move away from a held box before
the stretched arm pulls it::

    python docs/tools/arm_reach.py runs/carry_box
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin

from wbc.control.runner import scenario_robot_config
from wbc.robot.model import load_robot
from wbc.scenario import load_scenario


def reach(run: Path, side: str = "left") -> dict[str, float]:
    """The elbow angle [rad], the shoulder-grasp distance and its largest value [m], and the
    slack [m] of ``side``'s arm at the last tick of the run's squeeze."""
    scenario = load_scenario(str(run / "scenario.yaml"))
    robot = load_robot(scenario_robot_config(scenario))
    model = robot.model
    data = model.createData()
    with np.load(run / "log.npz") as log:
        phases = json.loads(str(log["_meta"]))["phases"]
        q = log["q"][np.flatnonzero(log["phase"] == phases.index("squeeze"))[-1]].copy()
    shoulder = model.getJointId(f"arm_{side}_2_joint")
    hand = robot.frame_id(robot.frame(f"{side}_hand"))
    elbow = model.joints[model.getJointId(f"arm_{side}_4_joint")].idx_q

    def distance(angle: float) -> float:
        qq = q.copy()
        qq[elbow] = angle
        pin.framesForwardKinematics(model, data, qq)
        return float(np.linalg.norm(data.oMf[hand].translation - data.oMi[shoulder].translation))

    lo, hi = model.lowerPositionLimit[elbow], model.upperPositionLimit[elbow]
    best = max(distance(a) for a in np.linspace(lo, hi, 400))
    now = distance(float(q[elbow]))
    return {"elbow_rad": float(q[elbow]), "distance_m": now, "full_reach_m": best,
            "slack_m": best - now}  # fmt: skip


if __name__ == "__main__":
    for side in ("left", "right"):
        r = reach(Path(sys.argv[1]), side)
        print(
            f"{side}: elbow {r['elbow_rad']:+.3f} rad, shoulder-grasp {r['distance_m']:.4f} m, "
            f"full reach {r['full_reach_m']:.4f} m, slack {1000 * r['slack_m']:.1f} mm"
        )
