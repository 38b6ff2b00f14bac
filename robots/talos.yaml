# PAL Robotics Talos, from example-robot-data (talos_reduced: 32 actuated joints, nv = 38).
name: talos
urdf: talos_data/robots/talos_reduced.urdf
srdf: talos_data/srdf/talos.srdf
mass_kg: 90.27
frames:
  left_sole: left_sole_link        # on the ground, under the ankle (URDF: 0.107 m below leg_X_6)
  right_sole: right_sole_link
  left_hand: left_grasp            # centre of the palm contact (extra frame below)
  right_hand: right_grasp
  left_wrist_ft: wrist_left_ft_link
  right_wrist_ft: wrist_right_ft_link
  left_ankle_ft: leg_left_6_link   # the ankle F/T sensor sits between leg_X_6 and the sole
  right_ankle_ft: leg_right_6_link
  pelvis: base_link
  torso: torso_2_link
extra_frames:
  left_grasp: {parent: wrist_left_ft_tool_link, xyz: [0.0, 0.0, -0.12]}
  right_grasp: {parent: wrist_right_ft_tool_link, xyz: [0.0, 0.0, -0.12]}
nominal_posture:
  srdf_state: half_sitting
sole:
  # flat bottom of the foot mesh (ankle_X_collision.stl, vertices within 2 mm of the sole):
  # x in [-0.108, 0.097], y in [-0.062, 0.062] in the sole frame
  length: 0.205
  width: 0.124
  center: [-0.0058, 0.0]
balance:             # the carry controller's balance feedback (docs/theory.md section 7)
  dcm_gain: 1.0              # [m/m] DCM feedback while walking (off: carry_box 3.00 -> 1.71 cm)
  # Standing with the box, no joint's inverse statics above 0.8 of its effort limit, or the
  # box is brought in (wbc.control.effort): with 20 kg at 0.34 m the torso pitch needed 1.02
  # of its 200 N m standing and the hip pitch 1.05 of its 160 N m in single support (about
  # twice its standing share: 0.46); 0-15 kg boxes stay below 0.7.
  effort_ratio: 0.8          # [1]
  dcm_integral_gain: 0.0     # [1/s] DCM integral off (1.5: carry_box 3.00 -> 0.95 cm, the place)
  # [rad/(N m s)] with stabilizer.foot_damping (off by default: carry_box 3.00 -> 2.94 cm, the
  # place; the lift 3.45 -> 5.18 cm); 0.01 with a 0.05 rad bound: 0.92 cm, the step back
  foot_damping_admittance: 0.005
squeeze:             # how its hands squeeze a box (a scenario's controller.squeeze overrides)
  # At least 150 N per hand (at 110 N a 10 kg box with its CoG 4 cm off turned 37 degrees in
  # the grasp as it was lifted); more once the box is identified: 1.5 times what friction 0.8
  # needs for its weight and for the torque of its CoG offset (wbc.scenario.model.SqueezeConfig),
  # at most what the arms can add within balance.effort_ratio of their effort limits
  # (wbc.control.effort: 190-220 N in the carry posture; at 240 N the shoulders saturated and
  # the arms dropped a 15 kg box).
  force: 150.0               # [N]
  max_offset: 0.05           # [m]
  safety: 1.5                # [1]
  # Ramped up from the contact force: started at 150 N the palms jolted the body.
  ramp_from_contact: true
gait:                # how its walks are planned (wbc.gait); a walk phase's targets override
  step_duration: 1.2         # [s] (with the 10 kg box: at 0.9 s the weight transfer overshot)
  double_support_ratio: 0.4
  step_height: 0.04          # [m]
  max_step_length: 0.1       # [m] forward or backward
pd:
  default: {kp: 300.0, kd: 10.0}
  overrides:
    # Stiff leg servos: with the pelvis upright (tasks/carry.yaml), at kp 3000 carry_box's walk
    # with the 10 kg box fell, at 5000 the ZMP spent 42 % of it within 2 cm of a sole edge, at
    # 8000 12 %.
    "leg_*": {kp: 8000.0, kd: 250.0}
    "torso_*": {kp: 2000.0, kd: 40.0}
    "arm_*_[1234]_joint": {kp: 3000.0, kd: 30.0}   # stiff enough to squeeze a box by position
    "arm_*_[567]_joint": {kp: 1000.0, kd: 10.0}
    "gripper_*": {kp: 50.0, kd: 1.0}
effort_limits:
  # The example-robot-data URDF gives the arms 3-45 N m (wrist 3 N m), too weak to hold the
  # 6 kg per arm PAL specifies; these bounds let the arms hold the carry scenarios' boxes.
  "arm_left_1_joint": 150.0
  "arm_left_2_joint": 150.0
  "arm_left_3_joint": 150.0
  "arm_left_4_joint": 150.0
  "arm_left_5_joint": 80.0
  "arm_left_6_joint": 80.0
  "arm_left_7_joint": 80.0
  "arm_right_1_joint": 150.0
  "arm_right_2_joint": 150.0
  "arm_right_3_joint": 150.0
  "arm_right_4_joint": 150.0
  "arm_right_5_joint": 80.0
  "arm_right_6_joint": 80.0
  "arm_right_7_joint": 80.0
  # The URDF's 78 N m at the torso joints cannot hold the upper body with the arms forward
  # (45-57 N m measured without a box) and a 10 kg box (111-146 N m): in carry_box the torso
  # rested on its joint stop, the pelvis pitched 45 deg back, and walking drove the hip yaw
  # joints into their limits. 200 N m, as the arms' above (PAL: 6 kg per outstretched arm,
  # which needs more than 78 N m at the torso too).
  "torso_1_joint": 200.0
  "torso_2_joint": 200.0
# The carry controller adds the gravity torques of the upper body to these joints' targets
# (the legs are loaded through the feet: their feed-forward is the inverse statics).
gravity_feedforward_joints: ["arm_*", "torso_*", "head_*", "gripper_*"]
hand_pad:
  # Four rubber studs in a 7 x 8 cm square on the flat side of each gripper, 5 mm proud of
  # it, on mirror-image sides (the right grasp frame is the left's mirror image with x
  # flipped): the squeeze of wbc.control presses them on the box (MuJoCo only, massless).
  points: [[-0.058, 0.035, 0.06], [-0.058, -0.035, 0.06], [-0.058, 0.035, -0.02], [-0.058, -0.035, -0.02]]
  right_points: [[0.058, 0.035, 0.06], [0.058, -0.035, 0.06], [0.058, 0.035, -0.02], [0.058, -0.035, -0.02]]
  radius: 0.008
palm:
  # The face that squeezes a box: the flat side of each gripper, about at the studs' tips
  # (centres 5.8 cm from the grasp point, radius 8 mm); left -x, right +x of the grasp frames.
  left_axis: [-1.0, 0.0, 0.0]
  right_axis: [1.0, 0.0, 0.0]
  depth: 0.065
  # Fingers pointing down while holding a box: the forearms clear of its top edge.
  wrist_pitch: 1.37
# The thigh mesh's convex hull is 0.28 m wide down to the knee (the hip actuator at its top):
# cut into slabs, each with its own hull, the legs clear stands and a held box as the real
# legs do (wbc.robot.mujoco_slices).
collision_slices: {leg_left_3_link: 5, leg_right_3_link: 5, leg_left_4_link: 4, leg_right_4_link: 4}
