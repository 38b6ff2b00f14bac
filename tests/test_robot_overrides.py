"""A scenario's ``robot_overrides``: servo gains matched before the robot file's patterns,
effort limits replacing the file's, the rest of the robot file kept."""

from wbc.robot.config import load_robot_config
from wbc.robot.model import load_robot
from wbc.scenario import load_scenario
from wbc.scenario.model import scenario_robot_config


def test_talos_legs_and_torso_are_the_robot_files():
    """Talos's stiff legs and strong torso are facts of the robot (robots/talos.yaml), not
    of the scenarios that carry a box."""
    robot = load_robot(load_robot_config("talos"))
    assert robot.pd_gains("leg_left_4_joint").kp == 8000.0
    assert robot.pd_gains("leg_right_1_joint").kd == 250.0
    assert robot.effort_limits[robot.joint_index("torso_2_joint")] == 200.0


def test_a_scenario_overrides_legs_and_torso():
    overrides = [
        "robot_overrides.pd.leg_*={kp: 7000.0, kd: 200.0}",
        "robot_overrides.effort_limits.torso_2_joint=150.0",
    ]
    scenario = load_scenario("carry_box", overrides)
    base = load_robot_config("talos")
    config = scenario_robot_config(scenario)
    robot = load_robot(config)
    # the scenario's "leg_*" pattern first, whatever the file says for the legs
    assert robot.pd_gains("leg_left_4_joint").kp == 7000.0
    assert robot.pd_gains("leg_right_1_joint").kd == 200.0
    # the file's other patterns unchanged
    assert robot.pd_gains("arm_left_2_joint") == load_robot(base).pd_gains("arm_left_2_joint")
    assert config.effort_limits["torso_2_joint"] == 150.0
    assert config.effort_limits["arm_left_1_joint"] == base.effort_limits["arm_left_1_joint"]
    # the effort limit reaches the actuators (MuJoCo's force ranges are built from these)
    assert robot.effort_limits[robot.joint_index("torso_2_joint")] == 150.0
    # the robot file itself is untouched
    assert base.effort_limits["torso_2_joint"] == 200.0


def test_scenario_without_overrides_keeps_the_robot_file():
    scenario = load_scenario("lift_box")
    assert scenario_robot_config(scenario) == load_robot_config("talos")
