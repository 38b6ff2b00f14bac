"""Fixed contacts: sole frames held at their placement (equality rows)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin
from pydantic import Field

from wbc.errors import ConfigError
from wbc.ik.configuration import Configuration
from wbc.ik.constraint import Constraint, Equalities
from wbc.ik.naming import resolve_frame
from wbc.ik.params import BuildContext, ConstraintParams
from wbc.ik.registry import CONSTRAINTS
from wbc.ik.tasks.frame import rotation_error

if TYPE_CHECKING:
    from wbc.robot import Robot

_AXES = ("x", "y", "z", "rx", "ry", "rz")


@CONSTRAINTS.register("contact")
class Contact(Constraint):
    """Each frame keeps its placement: ``J_f v = -gain e_f / dt``, 6 rows per frame.

    ``e_f`` is the pose error (world axes, as :class:`~wbc.ik.tasks.PoseTask`) to
    the placement captured at the first tick (or set with :meth:`set_placement`),
    so drift from integration is removed instead of accumulating.

    Args:
        name: constraint name.
        frames: ``(label, frame_id)`` per contact, label used in row names.
        gain: fraction of the drift removed per tick.
    """

    class Params(ConstraintParams):
        frames: list[str] = Field(default_factory=lambda: ["left_sole", "right_sole"])
        gain: float = Field(0.5, ge=0.0, le=1.0)

    def __init__(self, name: str, frames: list[tuple[str, int]], *, gain: float = 0.5) -> None:
        super().__init__(name)
        self.frames = list(frames)
        self.gain = gain
        self.placements: dict[int, pin.SE3] = {}
        # per frame: the placement last read and views of its rotation and translation
        self._views: dict[int, tuple[pin.SE3, np.ndarray, np.ndarray]] = {}
        self.labels = [f"{label} {axis}" for label, _ in self.frames for axis in _AXES]

    def initialize(self, configuration: Configuration) -> None:
        for _, fid in self.frames:
            if fid not in self.placements:
                self.placements[fid] = pin.SE3(configuration.T_world_frame(fid))

    def set_placement(self, frame_id: int, T_world_frame: pin.SE3) -> None:
        """Hold ``frame_id`` at a new placement (e.g. after a step)."""
        self.placements[frame_id] = pin.SE3(T_world_frame)

    def compute(self, configuration: Configuration, dt: float) -> Equalities:
        if len(self.placements) < len(self.frames):
            self.initialize(configuration)
        A = np.empty((6 * len(self.frames), configuration.nv))
        b = np.empty(6 * len(self.frames))
        k = -self.gain / dt
        views = self._views
        for i, (_, fid) in enumerate(self.frames):
            R, p = configuration.frame_placement(fid)
            ref = self.placements[fid]  # (the dict is the public interface: read every tick)
            ref_views = views.get(fid)
            if ref_views is None or ref_views[0] is not ref:
                ref_views = views[fid] = (ref, ref.rotation, ref.translation)
            J = configuration.frame_jacobian(fid)
            e_rot, D = rotation_error(R, ref_views[1])
            r = 6 * i
            A[r : r + 3] = J[:3]
            np.dot(D, J[3:], out=A[r + 3 : r + 6])
            np.subtract(p, ref_views[2], out=b[r : r + 3])
            b[r + 3 : r + 6] = e_rot
        np.multiply(b, k, out=b)
        return Equalities(A, b, self.labels)

    @classmethod
    def from_params(cls, robot: Robot, params: Any, context: BuildContext) -> Contact:
        if not params.frames:
            raise ConfigError("contact needs at least one frame", key="frames")
        frames = []
        for i, f in enumerate(params.frames):
            _, fid = resolve_frame(robot, f, key=f"frames[{i}]")
            frames.append((f, fid))
        return cls(params.name, frames, gain=params.gain)
