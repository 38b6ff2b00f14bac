"""Robot models: configuration (``robots/*.yaml``), Pinocchio model, MuJoCo model."""

from wbc.robot.config import RobotConfig, load_robot_config
from wbc.robot.model import Robot, load_robot

__all__ = ["Robot", "RobotConfig", "load_robot", "load_robot_config"]
