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
  # grasp frames mid-hand, z from the fingers to the wrist (the rubber hand's -x), y as the
  # hand's: the left palm faces the hand's -y, the right the hand's +y (mirror images)
  left_grasp: {parent: left_rubber_hand, xyz: [0.07, 0.0, 0.01], rpy: [0.0, -1.5708, 0.0]}
  right_grasp: {parent: right_rubber_hand, xyz: [0.07, 0.0, 0.01], rpy: [0.0, -1.5708, 0.0]}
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
balance:             # the carry controller's balance feedback (docs/theory.md section 7)
  # DCM feedback while walking, measured against the support: without it the walk's ZMP
  # reached the sole edges; gain 0.6: 1.66 cm, 1.0: 1.95 cm, 1.3: 1.87 cm (walking generator
  # before wbc.gait); 0.8 kept
  dcm_gain: 0.8              # [m/m]
squeeze:             # how its hands squeeze a box (a scenario's controller.squeeze overrides)
  # 40 N per hand at least: at 30 N the 2 kg box crept 0.6 cm back in the hands in the
  # stand-up and hold, and slid 0.5 cm more when the place started (slip 1.2 cm). More once
  # the box is identified (safety 2, the controller's friction 0.8, the studs' 3 cm lever, at
  # most 60 N): a CoG 3 cm forward of the grasp tipped the box 10 degrees in the hands as it
  # was lowered and it was set down 6-9 cm off target (carry_box_g1).
  force: 40.0                # [N]
  approach_speed: 0.06       # [m/s]
  max_offset: 0.04           # [m]
  safety: 2.0                # [1]
  pad_radius: 0.03           # [m]
  max_force: 60.0            # [N]
gait:                # how its walks are planned (wbc.gait); a walk phase's targets override
  step_duration: 0.7         # [s]
  double_support_ratio: 0.25
  step_height: 0.03          # [m]
  max_step_length: 0.06      # [m] forward or backward (carry_box_g1's walk: 20 steps of 6 cm)
  max_step_turn: 0.2         # [rad]
  zmp_inset: 0.005   # [m] the measured single-support ZMP ran 3 cm outwards of the reference
pd:
  default: {kp: 200.0, kd: 5.0}   # arms: the squeeze torques bend softer arms up and back
  overrides:
    "*_hip_*": {kp: 1000.0, kd: 20.0}
    "*_knee_*": {kp: 1000.0, kd: 20.0}
    "*_ankle_*": {kp: 600.0, kd: 12.0}
    "waist_*": {kp: 300.0, kd: 8.0}
# The carry controller adds the gravity torques of the upper body to these joints' targets.
gravity_feedforward_joints: ["left_shoulder*", "right_shoulder*", "left_elbow*", "right_elbow*", "left_wrist*", "right_wrist*", "waist_*"]
hand_pad:
  # Four studs in a 6.5 x 9 cm rectangle on the palm side of each rubber hand (its convex hull
  # reaches y = -0.048 / +0.048), 1 cm proud of it: a squeezed box touches each hand at
  # four known points whatever the hull's curvature (MuJoCo only, massless).
  points: [[0.035, -0.05, 0.045], [-0.03, -0.05, 0.045], [0.035, -0.05, -0.045], [-0.03, -0.05, -0.045]]
  right_points: [[0.035, 0.05, 0.045], [-0.03, 0.05, 0.045], [0.035, 0.05, -0.045], [-0.03, 0.05, -0.045]]
  radius: 0.008
palm:
  # The face that squeezes a box: the studs' tips on the palm side (their centres 5 cm from
  # the grasp point, radius 8 mm), left -y, right +y of the grasp frames.
  left_axis: [0.0, -1.0, 0.0]
  right_axis: [0.0, 1.0, 0.0]
  depth: 0.058
