# Unitree G1 (29 DoF, rev 1.0), from example-robot-data.
name: g1
urdf: g1_description/urdf/g1_29dof_rev_1_0.urdf
mass_kg: 33.34
frames:
  left_sole: left_sole
  right_sole: right_sole
  left_hand: left_grasp
  right_hand: right_grasp
  left_wrist_ft: left_wrist_yaw_link
  right_wrist_ft: right_wrist_yaw_link
  left_ankle_ft: left_ankle_roll_link
  right_ankle_ft: right_ankle_roll_link
  pelvis: pelvis
  torso: torso_link
extra_frames:
  # the URDF's foot contact spheres sit at z = -0.03 and x in [-0.05, 0.12] (ankle_roll frame)
  left_sole: {parent: left_ankle_roll_link, xyz: [0.035, 0.0, -0.035]}
  right_sole: {parent: right_ankle_roll_link, xyz: [0.035, 0.0, -0.035]}
  left_grasp: {parent: left_rubber_hand, xyz: [0.0, 0.0, 0.0]}
  right_grasp: {parent: right_rubber_hand, xyz: [0.0, 0.0, 0.0]}
nominal_posture:
  joints:
    left_hip_pitch_joint: -0.2
    left_knee_joint: 0.42
    left_ankle_pitch_joint: -0.22  # = -(hip + knee): sole flat
    right_hip_pitch_joint: -0.2
    right_knee_joint: 0.42
    right_ankle_pitch_joint: -0.22
    left_shoulder_roll_joint: 0.2
    right_shoulder_roll_joint: -0.2
    left_elbow_joint: 0.9
    right_elbow_joint: 0.9
sole:
  length: 0.18
  width: 0.07
  center: [0.0, 0.0]
pd:
  default: {kp: 100.0, kd: 3.0}
  overrides:
    "*_hip_*": {kp: 400.0, kd: 10.0}
    "*_knee_*": {kp: 400.0, kd: 10.0}
    "*_ankle_*": {kp: 300.0, kd: 8.0}
    "waist_*": {kp: 300.0, kd: 8.0}
