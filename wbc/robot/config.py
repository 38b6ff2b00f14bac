"""Robot configuration files (``robots/*.yaml``), validated on load.

A robot file names the URDF of ``example-robot-data``, the frames the
controller needs, the nominal posture, the sole rectangle, joint PD gains and
effort limits. Names of frames and joints are checked against the model in
:func:`wbc.robot.model.load_robot`.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

from pydantic import Field, field_validator

from wbc.config.loader import StrictModel, load_yaml, validate
from wbc.paths import resolve

# Finite: NaN and infinity are refused (YAML reads .nan and .inf as floats).
Finite = Annotated[float, Field(allow_inf_nan=False)]
Vec3 = tuple[Finite, Finite, Finite]
Positive = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]


class RobotFrames(StrictModel):
    """Names of the model frames the controller uses (URDF link or extra-frame names)."""

    left_sole: str
    right_sole: str
    left_hand: str
    right_hand: str
    left_wrist_ft: str
    right_wrist_ft: str
    left_ankle_ft: str
    right_ankle_ft: str
    pelvis: str
    torso: str


class ExtraFrame(StrictModel):
    """A frame added to the model, fixed to a parent frame (e.g. a sole the URDF lacks)."""

    parent: str
    xyz: Vec3 = (0.0, 0.0, 0.0)  # [m] in the parent frame
    rpy: Vec3 = (0.0, 0.0, 0.0)  # [rad] roll, pitch, yaw in the parent frame


class SoleConfig(StrictModel):
    """The sole rectangle, in the sole frame (x forward, z up, origin on the ground)."""

    length: Positive  # [m] along x
    width: Positive  # [m] along y
    center: tuple[Finite, Finite] = (0.0, 0.0)  # [m] rectangle centre in the sole frame
    thickness: Positive = 0.01  # [m] of the collision box MuJoCo gets for the sole
    collision_box: bool = True  # replace the URDF foot collisions by the sole box in MuJoCo


class PDGains(StrictModel):
    """Joint-space PD gains of a position actuator."""

    kp: Positive  # [N m / rad]
    kd: NonNegative  # [N m s / rad]


class PDConfig(StrictModel):
    """Default gains, and overrides by joint-name glob pattern (first match wins)."""

    default: PDGains
    overrides: dict[str, PDGains] = Field(default_factory=dict)


class NominalPosture(StrictModel):
    """Nominal (standing) posture: an SRDF group state and/or explicit joint values [rad]."""

    srdf_state: str | None = None
    joints: dict[str, Finite] = Field(default_factory=dict)


class HandPad(StrictModel):
    """Small collision spheres on each hand (MuJoCo only, massless), like a gripper's rubber
    studs: a squeezed box touches each hand at these points whatever the hand's exact
    orientation (a flat pad a few degrees off touches on one edge, and pivots).

    Attributes:
        points: sphere centres in the left hand's frame [m].
        right_points: sphere centres in the right hand's frame [m] (default: ``points``).
        radius: sphere radius [m].
    """

    points: list[Vec3]
    right_points: list[Vec3] | None = None
    radius: Positive = 0.008


class GaitConfig(StrictModel):
    """How the robot's walks are planned (:mod:`wbc.gait`): the robot's values, which a
    walk phase's targets of the same names override."""

    step_duration: Positive = 1.2  # [s] one step (single + double support)
    double_support_ratio: Annotated[float, Field(gt=0.0, lt=1.0)] = 0.4
    step_height: NonNegative = 0.04  # [m] swing-foot apex
    max_step_length: Positive = 0.1  # [m] bound of a step's advance, forward or backward
    max_step_lateral: Positive = 0.05  # [m] bound of a step's sideways advance
    max_step_turn: Positive = 0.3  # [rad] bound of a step's turn

    #: [m] the single-support ZMP reference this far from the stance sole's centre towards
    #: the other foot: in single support the measured ZMP of the G1 (7 cm soles) ran 3 cm
    #: outwards of its reference (walk min margin 0.6 cm at 0, 1.3 cm at 5 mm)
    zmp_inset: Annotated[float, Field(ge=0.0, le=0.02)] = 0.0


class BalanceConfig(StrictModel):
    """The robot's gains of the carry controller's balance feedback (a scenario's
    ``controller.stabilizer`` overrides them)."""

    #: [m/m] DCM feedback on the CoM reference while walking: on Talos with the 10 kg box
    #: it moved the side step's min ZMP margin 1.7 -> 3.6 cm
    dcm_gain: NonNegative = 1.0
    #: [1] share of each joint's effort limit the standing posture holding a box may ask for
    #: before the box is brought in (wbc.control.effort; 0: never)
    effort_ratio: NonNegative = 0.0
    #: [1/s] the DCM error's leaky integral [m s] on the CoM reference (0: off)
    dcm_integral_gain: NonNegative = 0.0
    #: [rad/(N m s)] foot damping's ankle admittance (used with ``stabilizer.foot_damping``)
    foot_damping_admittance: NonNegative = 0.005


class SqueezeDefaults(StrictModel):
    """How the robot's hands squeeze a box (``squeeze:`` in robots/*.yaml): the robot's
    values of the carry controller's squeeze, which a scenario's ``controller.squeeze``
    overrides (the meaning of each: :class:`wbc.scenario.model.SqueezeConfig`)."""

    force: Positive = 100.0  # [N] desired inward force per hand
    approach_speed: Positive = 0.08  # [m/s] inward speed before contact
    max_offset: Positive = 0.12  # [m] bound of the inward hand offset
    safety: NonNegative = 0.0  # [1] of the adaptive squeeze once the box is identified (0: off)
    pad_radius: Positive = 0.04  # [m] torsional lever of a palm's contact
    max_force: Positive = 400.0  # [N] bound of the adaptive squeeze per hand
    ramp_from_contact: bool = False  # the squeeze rises from the contact force (False: at once)


#: [rad] the forearm's default angle above horizontal while holding (robots/*.yaml palm)
WRIST_PITCH = 0.3


class PalmConfig(StrictModel):
    """The face of each hand that presses on a box when the carry controller squeezes it.

    Attributes:
        left_axis: unit normal of the left hand's face in the left grasp frame (out of the
            hand, into the box), shape (3,).
        right_axis: the same for the right hand, in the right grasp frame, shape (3,).
        depth: distance of the face from the grasp point along its normal [m].
        wrist_pitch: the forearm's angle above horizontal while the hands hold a box [rad]
            (Talos 1.37: fingers pointing down, the forearms clear of the box).
    """

    left_axis: Vec3
    right_axis: Vec3
    depth: NonNegative
    wrist_pitch: float = WRIST_PITCH

    @field_validator("left_axis", "right_axis")
    @classmethod
    def _unit(cls, axis: Vec3) -> Vec3:
        norm = math.sqrt(sum(c * c for c in axis))
        if abs(norm - 1.0) > 1e-6:
            raise ValueError(f"must be a unit vector [x, y, z], its norm is {norm:g}")
        return axis


class RobotConfig(StrictModel):
    """One robot file, ``robots/<name>.yaml``."""

    name: str
    urdf: str  # relative to example-robot-data/robots, or absolute
    srdf: str | None = None
    mass_kg: Positive | None = None  # expected total mass [kg], checked on load when given
    frames: RobotFrames
    extra_frames: dict[str, ExtraFrame] = Field(default_factory=dict)
    nominal_posture: NominalPosture = Field(default_factory=NominalPosture)
    sole: SoleConfig
    gait: GaitConfig = Field(default_factory=GaitConfig)
    balance: BalanceConfig = Field(default_factory=BalanceConfig)
    squeeze: SqueezeDefaults = Field(default_factory=SqueezeDefaults)
    pd: PDConfig
    effort_limits: dict[str, Positive] = Field(default_factory=dict)  # [N m] overrides of the URDF
    locked_joints: list[str] = Field(default_factory=list)  # held at their nominal value
    #: fnmatch patterns of the joints whose targets get the gravity feed-forward of the
    #: carry controller (the upper body; the legs are loaded through the feet)
    gravity_feedforward_joints: list[str] = Field(default_factory=list)
    hand_pad: HandPad | None = None  # collision pad on both hands (MuJoCo), e.g. for squeezing
    #: the hands' faces that squeeze a box (None: the robot grasps nothing; a scenario with
    #: grasp phases is refused)
    palm: PalmConfig | None = None
    #: body -> number of slabs its collision mesh is cut into (MuJoCo; wbc.robot.mujoco_slices)
    collision_slices: dict[str, Annotated[int, Field(ge=1, le=16)]] = Field(default_factory=dict)
    source: str | None = Field(default=None, exclude=True)  # file the config came from


def load_robot_config(name_or_path: str | Path) -> RobotConfig:
    """Load and validate ``robots/<name>.yaml`` (or a path to such a file).

    Raises:
        ConfigError: the file is missing, malformed, or a key is wrong (names file and key).
    """
    path = resolve("robots", name_or_path)
    config = validate(RobotConfig, load_yaml(path), file=path)
    config.source = str(path)
    return config
