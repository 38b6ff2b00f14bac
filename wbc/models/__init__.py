"""The paper's models (Harada et al., ICRA 2005) in numpy.

ZMP, load limit, compensation, identification.

Plain arrays in, dataclasses out; no dependency on the IK or the simulator.
Sign conventions and the corrected equations are in ``docs/theory.md``.
"""

from wbc.models._common import GRAVITY, ModelError, ShapeError
from wbc.models.compensation import (
    Compensation,
    WaistShiftCompensator,
    augmented_com,
    robot_com_target,
    waist_shift,
)
from wbc.models.identification import (
    HandModel,
    ObjectEstimate,
    ObjectIdentifier,
    WristSample,
    com_from_wrist_moments,
)
from wbc.models.lift_off import LiftOffDetector
from wbc.models.load_limit import LiftCheck, LoadLimit, check_lift, eq11_load_limit, load_limit
from wbc.models.zmp import (
    cop_from_foot_wrenches,
    zmp_from_hand_wrenches,
    zmp_from_object_dynamics,
    zmp_shift_from_hand_load,
    zmp_with_hand_load,
)

__all__ = [
    "GRAVITY",
    "Compensation",
    "HandModel",
    "LiftCheck",
    "LiftOffDetector",
    "LoadLimit",
    "ModelError",
    "ObjectEstimate",
    "ObjectIdentifier",
    "ShapeError",
    "WaistShiftCompensator",
    "WristSample",
    "augmented_com",
    "check_lift",
    "com_from_wrist_moments",
    "cop_from_foot_wrenches",
    "eq11_load_limit",
    "load_limit",
    "robot_com_target",
    "waist_shift",
    "zmp_from_hand_wrenches",
    "zmp_from_object_dynamics",
    "zmp_shift_from_hand_load",
    "zmp_with_hand_load",
]
