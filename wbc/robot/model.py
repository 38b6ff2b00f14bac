"""The Pinocchio view of a robot: model with a free-flyer, named frames, nominal posture.

:func:`load_robot` reads ``robots/<name>.yaml``, builds the Pinocchio model from
the URDF it names, adds the extra frames, checks every frame and joint name of
the file against the model, and places the nominal posture with both soles on
the ground (z = 0).
"""

from __future__ import annotations

import fnmatch
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np
import pinocchio as pin

from wbc.errors import ConfigError, FrameNotFound, JointNotFound
from wbc.robot.assets import package_dirs, resolve_asset
from wbc.robot.config import PDGains, RobotConfig, load_robot_config


@dataclass
class Robot:
    """A robot: its validated configuration and Pinocchio model.

    Attributes:
        config: the validated robot file.
        model: Pinocchio model with a free-flyer root (``nq = 7 + n``, ``nv = 6 + n``).
        urdf_path: the URDF the model was built from.
        q_nominal: nominal configuration, shape (nq,), soles on the ground.
    """

    config: RobotConfig
    model: pin.Model
    urdf_path: Path
    q_nominal: np.ndarray = field(repr=False)

    @property
    def name(self) -> str:
        return self.config.name

    @cached_property
    def joint_names(self) -> list[str]:
        """Actuated joint names, in model (``q[7:]``) order."""
        return [str(n) for n in self.model.names[2:]]

    @cached_property
    def frame_names(self) -> list[str]:
        return [f.name for f in self.model.frames]

    @cached_property
    def mass(self) -> float:
        """Total mass [kg]."""
        return float(sum(inertia.mass for inertia in self.model.inertias))

    def new_data(self) -> pin.Data:
        return self.model.createData()

    @cached_property
    def _frame_ids(self) -> dict[str, int]:
        """Frame index by name, the first frame of a name as ``getFrameId`` finds it (the
        controller asks every tick; Pinocchio searches the frames by name each time)."""
        ids: dict[str, int] = {}
        for i, frame in enumerate(self.model.frames):
            ids.setdefault(frame.name, i)
        return ids

    def frame_id(self, name: str, *, key: str | None = None) -> int:
        """Index of a frame; :class:`FrameNotFound` lists the frames that exist."""
        fid = self._frame_ids.get(name)
        if fid is None:
            raise FrameNotFound(
                f"unknown frame '{name}'",
                file=self.config.source,
                key=key,
                choices=self.frame_names,
            )
        return fid

    def joint_index(self, name: str, *, key: str | None = None) -> int:
        """Index of an actuated joint in ``q[7:]`` and ``v[6:]``."""
        try:
            return self.joint_names.index(name)
        except ValueError:
            raise JointNotFound(
                f"unknown joint '{name}'",
                file=self.config.source,
                key=key,
                choices=self.joint_names,
            ) from None

    def frame(self, role: str) -> str:
        """Frame name for a role of ``config.frames``, e.g. ``"left_sole"``."""
        return str(getattr(self.config.frames, role))

    def pd_gains(self, joint: str) -> PDGains:
        """PD gains of one joint: the first matching override pattern, else the default."""
        for pattern, gains in self.config.pd.overrides.items():
            if fnmatch.fnmatchcase(joint, pattern):
                return gains
        return self.config.pd.default

    @cached_property
    def effort_limits(self) -> np.ndarray:
        """Actuator effort limits [N m], shape (n,): URDF values, then the file's overrides."""
        limits = np.array(self.model.effortLimit[6:], dtype=float)
        for name, value in self.config.effort_limits.items():
            limits[self.joint_index(name, key=f"effort_limits.{name}")] = value
        return limits


def _srdf_state(srdf: Path, state: str, source: str | None) -> dict[str, float]:
    try:
        root = ET.parse(srdf).getroot()
    except ET.ParseError as exc:
        raise ConfigError(f"SRDF {srdf} is not valid XML: {exc}", file=source, key="srdf") from None
    names = [gs.get("name", "") for gs in root.iter("group_state")]
    for gs in root.iter("group_state"):
        if gs.get("name") == state:
            values: dict[str, float] = {}
            for joint in gs.iter("joint"):
                parts = (joint.get("value") or "").split()
                if len(parts) == 1:
                    values[joint.get("name", "")] = float(parts[0])
            return values
    raise ConfigError(
        f"SRDF {srdf} has no group state '{state}'",
        file=source,
        key="nominal_posture.srdf_state",
        choices=names,
    )


def _add_extra_frames(model: pin.Model, config: RobotConfig) -> None:
    for name, extra in config.extra_frames.items():
        key = f"extra_frames.{name}.parent"
        if not model.existFrame(extra.parent):
            raise FrameNotFound(
                f"unknown parent frame '{extra.parent}'",
                file=config.source,
                key=key,
                choices=[f.name for f in model.frames],
            )
        if model.existFrame(name):
            raise ConfigError(
                f"extra frame '{name}' already exists in the model",
                file=config.source,
                key=f"extra_frames.{name}",
            )
        parent = model.frames[model.getFrameId(extra.parent)]
        local = pin.SE3(pin.rpy.rpyToMatrix(np.array(extra.rpy)), np.array(extra.xyz))
        model.addFrame(
            pin.Frame(
                name,
                parent.parentJoint,
                model.getFrameId(extra.parent),
                parent.placement * local,
                pin.FrameType.OP_FRAME,
            )
        )


def _nominal_configuration(robot: Robot, values: dict[str, float]) -> np.ndarray:
    model = robot.model
    q = pin.neutral(model)
    for name, value in values.items():
        if name in ("root_joint", "floating_base_joint"):
            continue
        idx = robot.joint_index(name, key=f"nominal_posture.joints.{name}")
        q[7 + idx] = value
    q[7:] = np.clip(q[7:], model.lowerPositionLimit[7:], model.upperPositionLimit[7:])
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    soles = [robot.frame(r) for r in ("left_sole", "right_sole")]
    z = min(data.oMf[robot.frame_id(s)].translation[2] for s in soles)
    q[2] -= z
    return q


def load_robot(name_or_path: str | Path | RobotConfig) -> Robot:
    """Load a robot by name (``"talos"``, ``"g1"``), path of a robot file, or config.

    Raises:
        ConfigError: bad file; FrameNotFound / JointNotFound name the key and list valid names.
    """
    config = (
        name_or_path if isinstance(name_or_path, RobotConfig) else load_robot_config(name_or_path)
    )
    package_dirs()  # exports ROS_PACKAGE_PATH for package:// URIs
    urdf = resolve_asset(config.urdf, file=config.source, key="urdf")
    try:
        model = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
    except (ValueError, RuntimeError) as exc:
        raise ConfigError(f"cannot build a model: {exc}", file=config.source, key="urdf") from None
    _add_extra_frames(model, config)
    robot = Robot(config=config, model=model, urdf_path=urdf, q_nominal=np.zeros(model.nq))
    for role, frame_name in config.frames.model_dump().items():
        robot.frame_id(frame_name, key=f"frames.{role}")
    for pattern in config.pd.overrides:
        if not any(fnmatch.fnmatchcase(j, pattern) for j in robot.joint_names):
            raise JointNotFound(
                f"PD override pattern '{pattern}' matches no joint",
                file=config.source,
                key=f"pd.overrides.{pattern}",
                choices=robot.joint_names,
            )
    for joint in config.locked_joints:
        robot.joint_index(joint, key="locked_joints")
    _ = robot.effort_limits  # validates effort-limit joint names
    values: dict[str, float] = {}
    if config.nominal_posture.srdf_state:
        if config.srdf is None:
            raise ConfigError(
                "nominal_posture.srdf_state needs an 'srdf' file", file=config.source, key="srdf"
            )
        values.update(
            _srdf_state(
                resolve_asset(config.srdf, file=config.source, key="srdf"),
                config.nominal_posture.srdf_state,
                config.source,
            )
        )
    values.update(config.nominal_posture.joints)
    robot.q_nominal = _nominal_configuration(robot, values)
    if config.mass_kg is not None and abs(robot.mass - config.mass_kg) > 1e-3 * config.mass_kg:
        raise ConfigError(
            f"model mass {robot.mass:.3f} kg differs from the expected {config.mass_kg} kg",
            file=config.source,
            key="mass_kg",
        )
    return robot
