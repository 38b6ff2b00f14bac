"""Hard constraints, one per file; each class is registered under its YAML ``type:``."""

from wbc.ik.constraints.contact import Contact
from wbc.ik.constraints.held_joints import HeldJoints
from wbc.ik.constraints.joint_limits import JointLimits
from wbc.ik.constraints.support_polygon import SupportPolygon
from wbc.ik.constraints.velocity_limits import VelocityLimits

__all__ = ["Contact", "HeldJoints", "JointLimits", "SupportPolygon", "VelocityLimits"]
