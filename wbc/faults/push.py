"""Pushes: external forces on robot or box bodies through MuJoCo's ``xfrc_applied``.

``xfrc_applied`` holds, per body, a world-frame force and torque applied at the
body's centre of mass. A push acts at a point offset from the body origin, so
its torque about the centre of mass is ``(p - c) x f``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from wbc.errors import ConfigError
from wbc.faults.config import BODY_ALIASES, PushConfig


@dataclass(frozen=True)
class ResolvedPush:
    """A push with its MuJoCo body id and unit direction (world frame, shape (3,))."""

    config: PushConfig
    body_id: int
    direction: np.ndarray

    def active(self, t: float) -> bool:
        c = self.config
        return c.force > 0.0 and c.start <= t < c.start + c.duration


class PushSchedule:
    """The pushes of a run, applied at each physics step.

    Args:
        pushes: resolved pushes (see :meth:`build`).
    """

    def __init__(self, pushes: Sequence[ResolvedPush]) -> None:
        self.pushes = list(pushes)
        self._bodies = sorted({p.body_id for p in self.pushes})

    @classmethod
    def build(
        cls,
        pushes: Sequence[PushConfig],
        mj_model: mujoco.MjModel,
        aliases: Mapping[str, str],
        *,
        file: str | None = None,
    ) -> PushSchedule:
        """Resolve body names (``torso``, ``pelvis``, ``box`` through ``aliases``) to ids.

        Args:
            pushes: the push configurations.
            mj_model: the compiled model.
            aliases: MuJoCo body name of each alias, e.g. ``{"torso": "torso_2_link",
                "pelvis": "base_link", "box": "object"}``.
            file: scenario file, for error messages.

        Raises:
            ConfigError: unknown body (lists the aliases and the model's bodies).
        """
        resolved = []
        for i, push in enumerate(pushes):
            name = aliases.get(push.body, push.body)
            body_id = mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_BODY, name)
            if body_id < 0:
                bodies = [mj_model.body(b).name for b in range(1, mj_model.nbody)]
                what = f"unknown push body '{push.body}'"
                if name != push.body:
                    what = f"push body '{push.body}' (MuJoCo body '{name}') is not in this world"
                raise ConfigError(
                    what,
                    file=file,
                    key=f"faults.pushes[{i}].body",
                    choices=[*BODY_ALIASES, *bodies],
                )
            resolved.append(ResolvedPush(push, body_id, np.asarray(push.unit_direction())))
        return cls(resolved)

    def __bool__(self) -> bool:
        return any(p.config.force > 0.0 for p in self.pushes)

    def force_at(self, t: float) -> np.ndarray:
        """Total push force at time ``t`` [N], world frame, shape (3,) (for the log)."""
        total = np.zeros(3)
        for push in self.pushes:
            if push.active(t):
                total += push.config.force * push.direction
        return total

    def apply(self, mj_model: mujoco.MjModel, mj_data: mujoco.MjData, t: float) -> np.ndarray:
        """Write the pushes active at ``t`` into ``mj_data.xfrc_applied``; call before ``mj_step``.

        Only the rows of pushed bodies are written (zeroed when no push is active), so
        other users of ``xfrc_applied`` are not disturbed.

        Returns:
            The total push force [N], world frame, shape (3,).
        """
        del mj_model  # kinematics come from mj_data (xpos, xmat, xipos of the last step)
        for body in self._bodies:
            mj_data.xfrc_applied[body] = 0.0
        total = np.zeros(3)
        for push in self.pushes:
            if not push.active(t):
                continue
            f = push.config.force * push.direction
            R_world_body = mj_data.xmat[push.body_id].reshape(3, 3)
            p = mj_data.xpos[push.body_id] + R_world_body @ np.asarray(push.config.offset)
            c = mj_data.xipos[push.body_id]
            mj_data.xfrc_applied[push.body_id, :3] += f
            mj_data.xfrc_applied[push.body_id, 3:] += np.cross(p - c, f)
            total += f
        return total
