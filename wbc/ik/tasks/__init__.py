"""Tasks, one family per file; each class is registered under its YAML ``type:``."""

from wbc.ik.payload import Payload, augmented_com
from wbc.ik.tasks.axis import AxisAlignTask
from wbc.ik.tasks.com import CoMTask
from wbc.ik.tasks.damping import DampingTask
from wbc.ik.tasks.frame import OrientationTask, PoseTask, PositionTask
from wbc.ik.tasks.posture import PostureTask
from wbc.ik.tasks.relative import RelativePoseTask
from wbc.ik.tasks.waist import WaistTask

__all__ = [
    "AxisAlignTask",
    "CoMTask",
    "DampingTask",
    "OrientationTask",
    "Payload",
    "PoseTask",
    "PositionTask",
    "PostureTask",
    "RelativePoseTask",
    "WaistTask",
    "augmented_com",
]
