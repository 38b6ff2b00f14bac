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
from wbc.sim.faults.config import BODY_ALIASES, PushConfig


@dataclass(frozen=True)
class ResolvedPush:
    """A push with its MuJoCo body id and unit direction (world frame, shape (3,))."""

    config: PushConfig
    body_id: int
    direction: np.ndarray

    def active(self, t: float, phase_start: float | None = 0.0) -> bool:
        """Whether it acts at ``t`` [s]; its phase began at ``phase_start`` (None: not begun)."""
        c = self.config
        if c.force <= 0.0 or phase_start is None:
            return False
        return phase_start + c.start <= t < phase_start + c.start + c.duration


class PushSchedule:
    """The pushes of a run, applied at each physics step.

    Args:
        pushes: resolved pushes (see :meth:`build`).
    """

    def __init__(self, pushes: Sequence[ResolvedPush]) -> None:
        self.pushes = list(pushes)
        self._bodies = sorted({p.body_id for p in self.pushes})
        #: When each phase was first seen [s], for pushes timed from a phase.
        self.phase_starts: dict[str, float] = {}
        #: Pushes applied so far (index in ``pushes``) -> time they started [s].
        self.started: dict[int, float] = {}

    def _phase_start(self, push: ResolvedPush) -> float | None:
        if push.config.phase is None:
            return 0.0
        return self.phase_starts.get(push.config.phase)

    @classmethod
    def build(
        cls,
        pushes: Sequence[PushConfig],
        mj_model: mujoco.MjModel,
        aliases: Mapping[str, str],
        *,
        file: str | None = None,
        keys: Sequence[str] | None = None,
    ) -> PushSchedule:
        """Resolve body names (``torso``, ``pelvis``, ``box`` through ``aliases``) to ids.

        Args:
            pushes: the push configurations.
            mj_model: the compiled model.
            aliases: MuJoCo body name of each alias, e.g. ``{"torso": "torso_2_link",
                "pelvis": "base_link", "box": "object"}``.
            file: scenario file, for error messages.
            keys: dotted key of each push in that file (default ``faults.pushes[i]``).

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
                    key=f"{keys[i] if keys else f'faults.pushes[{i}]'}.body",
                    choices=[*BODY_ALIASES, *bodies],
                )
            resolved.append(ResolvedPush(push, body_id, np.asarray(push.unit_direction())))
        return cls(resolved)

    def __bool__(self) -> bool:
        return any(p.config.force > 0.0 for p in self.pushes)

    def apply(
        self,
        mj_model: mujoco.MjModel,
        mj_data: mujoco.MjData,
        t: float,
        phase: str | None = None,
    ) -> np.ndarray:
        """Write the pushes active at ``t`` into ``mj_data.xfrc_applied``; call before ``mj_step``.

        Only the rows of pushed bodies are written (zeroed when no push is active), so
        other users of ``xfrc_applied`` are not disturbed.

        Args:
            mj_model: the model (unused: kinematics come from ``mj_data``).
            mj_data: the data; its ``xpos``/``xmat``/``xipos`` are those of the last step.
            t: time [s].
            phase: the current scenario phase, for pushes timed from a phase.

        Returns:
            The total push force [N], world frame, shape (3,).
        """
        del mj_model
        if phase is not None:
            self.phase_starts.setdefault(phase, t)
        for body in self._bodies:
            mj_data.xfrc_applied[body] = 0.0
        total = np.zeros(3)
        for i, push in enumerate(self.pushes):
            if not push.active(t, self._phase_start(push)):
                continue
            self.started.setdefault(i, t)
            f = push.config.force * push.direction
            R_world_body = mj_data.xmat[push.body_id].reshape(3, 3)
            p = mj_data.xpos[push.body_id] + R_world_body @ np.asarray(push.config.offset)
            c = mj_data.xipos[push.body_id]
            mj_data.xfrc_applied[push.body_id, :3] += f
            mj_data.xfrc_applied[push.body_id, 3:] += np.cross(p - c, f)
            total += f
        return total
