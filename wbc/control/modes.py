"""The carry controller's modes: one explicit state per mode, owned by the controller.

Three independent modes, each changed only by the controller (on a phase's
:class:`~wbc.control.phase_io.Command`, or a lift it refuses):

- :class:`Grasp`, what the hands do with the box: ``FREE`` (the IK drives the arms; the
  box, if any, is not touched), ``CONTACT`` (arms under grasp impedance, closing on the
  box), ``SQUEEZE`` (the inward force regulated: the box is held), ``OPEN`` (released:
  nothing held).
- the arms: under grasp impedance, or :class:`ArmsHeld` (position-controlled, frozen at
  joint values while walking with the box).
- the load on the compensation, :data:`LoadState`: :class:`Carried` (the identified
  object), :class:`SettingDown` (the measured hand load, low-passed and never rising, as
  the support takes the box), :class:`Unloading` (after the touch-down: the hand-over's
  ramp, :class:`~wbc.control.filters.Unload`).

:attr:`Modes.mode` names the whole in one word for the per-tick output
(:class:`~wbc.control.tick_output.TickOutput`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

from wbc.control.filters import FallingLowPass, Unload
from wbc.scenario.model import ControllerConfig


class Grasp(Enum):
    """What the hands do with the box."""

    FREE = "free"
    CONTACT = "contact"
    SQUEEZE = "squeeze"
    OPEN = "open"


class Load(Enum):
    """Which load state a phase asks for (:data:`LoadState` holds its data)."""

    CARRIED = "carried"
    SETTING_DOWN = "setting_down"
    UNLOADING = "unloading"


class Mode(Enum):
    """The controller's mode in one word (logged per tick as its index, ``mode``)."""

    STANDING = "standing"  # hands free
    GRASPING = "grasping"  # closing on the box
    HOLDING = "holding"  # squeezing the box
    WALKING = "walking"  # a walk is under way (with or without a box)
    PLACING = "placing"  # setting the held box down
    RELEASED = "released"  # the box let go
    REFUSED = "refused"  # the lift refused the load: lowering the box, then failing


MODES = list(Mode)


@dataclass
class Carried:
    """The compensation carries the identified object (or nothing before the lift)."""

    kind: Load = field(default=Load.CARRIED, init=False)


@dataclass
class SettingDown:
    """The compensation follows the measured hand load: ``mass`` its low-pass, created on
    first use (``controller.set_down_cutoff_hz``)."""

    mass: FallingLowPass | None = None
    kind: Load = field(default=Load.SETTING_DOWN, init=False)


@dataclass
class Unloading:
    """The support has the box: the hands' load and the compensation follow ``unload``."""

    unload: Unload
    kind: Load = field(default=Load.UNLOADING, init=False)


LoadState = Carried | SettingDown | Unloading


@dataclass
class ArmsHeld:
    """The arms position-controlled, frozen at ``joints`` [rad] by joint name."""

    joints: dict[str, float]


@dataclass
class LiftRefused:
    """The lift met a load above eq. 11's limit ``limit_n`` [N]: the box goes back down."""

    limit_n: float


@dataclass
class Modes:
    """The controller's modes (see the module's docstring); the defaults are a standing
    robot's, hands free."""

    grasp: Grasp = Grasp.FREE
    arms: ArmsHeld | None = None
    load: LoadState = field(default_factory=Carried)
    refused: LiftRefused | None = None

    @property
    def impedance(self) -> bool:
        """Are the arms under grasp impedance (from the approach on)?"""
        return self.grasp is not Grasp.FREE

    @property
    def squeezing(self) -> bool:
        return self.grasp is Grasp.SQUEEZE

    @property
    def holding(self) -> bool:
        """Is a box (possibly) held: everything before the release (the estimator's object
        model is the measured load, nothing, until the lift)."""
        return self.grasp is not Grasp.OPEN

    @property
    def setting_down(self) -> bool:
        return self.load.kind is not Load.CARRIED

    @property
    def unload(self) -> Unload | None:
        return self.load.unload if isinstance(self.load, Unloading) else None

    def mode(self, walking: bool) -> Mode:
        """The mode in one word; ``walking``: a walk is under way."""
        if self.refused is not None:
            return Mode.REFUSED
        if walking:
            return Mode.WALKING
        if self.grasp is Grasp.OPEN:
            return Mode.RELEASED
        if self.setting_down:
            return Mode.PLACING
        if self.grasp is Grasp.SQUEEZE:
            return Mode.HOLDING
        if self.grasp is Grasp.CONTACT:
            return Mode.GRASPING
        return Mode.STANDING


def hand_over(cfg: ControllerConfig) -> bool:
    """Whether the lift is a hand-over (``controller.handover``): only with torque-controlled
    arms (``arm_torque_joints`` > 0), which realise a commanded load; position-controlled
    arms (the G1's) hold the box where it is whatever load is asked."""
    return cfg.handover and cfg.arm_torque_joints > 0
