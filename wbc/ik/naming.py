"""Frame and joint names of a stack resolved against a robot, with errors that list choices."""

from __future__ import annotations

from collections.abc import Sequence

from wbc.errors import FrameNotFound
from wbc.robot import Robot

#: frame roles of ``robots/*.yaml`` (``frames:``) that a stack may use instead of frame names
FRAME_ROLES = (
    "left_sole",
    "right_sole",
    "left_hand",
    "right_hand",
    "left_wrist_ft",
    "right_wrist_ft",
    "left_ankle_ft",
    "right_ankle_ft",
    "pelvis",
    "torso",
)


def resolve_frame(robot: Robot, name: str, *, key: str | None = None) -> tuple[str, int]:
    """Frame name and index of a role (``"left_hand"``) or a model frame name.

    Raises:
        FrameNotFound: neither a role nor a frame; lists roles and frames.
    """
    if name in FRAME_ROLES:
        name = robot.frame(name)
    if not robot.model.existFrame(name):
        raise FrameNotFound(
            f"unknown frame '{name}' (give a frame role or a model frame name)",
            key=key,
            choices=[*FRAME_ROLES, *robot.frame_names],
        )
    return name, int(robot.model.getFrameId(name))


def resolve_joints(robot: Robot, names: Sequence[str], *, key: str | None = None) -> list[int]:
    """Indices into ``q[7:]`` / ``v[6:]`` of actuated joints; JointNotFound lists the joints."""
    return [robot.joint_index(n, key=key) for n in names]
