# The carry stack on the Unitree G1 (scenarios/carry_box_g1.yaml, lift_box_g1.yaml): the
# same roles and levels as carry, with the G1's weights and joint speeds.
extends: carry
override:
  # A stiffer posture keeps the IK off the waist pitch limit (+-0.52 rad) in the squat,
  # where it otherwise twists the waist roll and hip yaw and rocks the robot.
  posture: {weight: 0.1}
  # Hands 100 and wrist axes 0.1: with 30 and 0.5 the wrist-axis task held the IK's hands
  # 2-3 cm above their targets, and every target moved to the measured palms (squeeze,
  # lift, place) let the IK rise by as much again, lifting the box off the post in the
  # squeeze and rocking the robot toe to heel.
  left_hand: {weight: 100.0}
  right_hand: {weight: 100.0}
  left_wrist_axis: {weight: 0.1}
  right_wrist_axis: {weight: 0.1}
  # Free until the stand-up (carry_g1_upright): held upright in the squat, the G1 could not
  # reach the box low enough.
  pelvis: {weight: 0.0}
  # [rad/s] The joints at most this fast: when the hand targets moved to the palms at the
  # squeeze's start the IK unbent the waist by 0.5 rad in 25 ms (the URDF allows 20-32
  # rad/s) and the robot rocked on its soles; unbounded the squat failed (mass error 68 %).
  velocity_limits:
    limits: {"waist_*": 0.5, "*_shoulder_*": 1.0, "*_elbow_*": 1.0, "*_wrist_*": 1.0, "*_hip_pitch_*": 1.0, "*_knee_*": 1.0, "*_ankle_pitch_*": 1.0}
