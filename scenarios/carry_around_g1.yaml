# The G1 lifts its 2 kg box as in carry_box_g1, then walks backwards 0.3 m away from the
# pick post, turns 90 degrees left on the spot, walks 0.8 m forward to a stand on its former
# left, places the box there, lets go and steps back. Every walk is planned by wbc.gait.
#   wbc run carry_around_g1
name: carry_around_g1
description: G1 lifts the box, walks backwards 0.3 m, turns 90 deg on the spot, walks 0.8 m, places, releases, steps back
robot: g1
world:
  stands:
    - {name: pick, size: [0.16, 0.05, 0.3], position: [0.3, 0.0, 0.15]}
    # on the robot's left once it has stepped back and turned
    - {name: place, size: [0.18, 0.16, 0.40], position: [-0.3, 1.08, 0.20]}
  object:                      # the truth: hidden from the controller
    size: [0.18, 0.22, 0.18]
    mass: 2.0
    friction: 1.2
    position: [0.3, 0.0, 0.39]
perception:
  place_position: [-0.3, 1.08, 0.495]
controller:
  # Inverse statics on the soles as the legs' feed-forward (as carry_box).
  leg_feedforward: true
  # The arm joints frozen in the IK while walking (as carry_box), at their joint targets
  # (position-controlled arms: hold_arms keeps the IK's reference angles, not the sagged
  # measured ones, which dropped the hands 1 cm at the walk start).
  walk_arm_position_control: true
  # The legs' feed-forward also carries the gait's planned CoM acceleration: with statics
  # only, the measured CoM lagged the IK's by 5-7 mm in each double support, the ZMP by 3 cm,
  # and the 7 cm sole tipped on its outer edge in single support (every walk fell).
  leg_feedforward_dynamics: true
  # Each walk and the place start from the measured feet: the feet slid 2.5 cm back when the
  # palms met the box, and the robot turns by up to 12 degrees while walking.
  reanchor: true
  # position-controlled arms pushed by the squeeze torques: the grasp impedance gains
  # (wbc/control/arm_impedance.py, sized for Talos) shake the light G1 arms and it falls
  arm_torque_joints: 0
  # Stack changes (the pelvis of carry_g1_upright) blend in over 1.5 s: a sudden pelvis
  # weight at the walk start lifted both feet off the floor.
  weight_blend_s: 1.5
  # The IK's hand targets at once (tuned without the rate limit of carry_box's Talos), and
  # the compensation's box at once when the arms are released at the place.
  ik_hand_speed: 0.0
  box_reference_blend_s: 0.0
phases:
  - {name: stand, action: stand, stack: carry_g1, duration: 0.5}
  - name: squat
    action: squat
    stack: carry_g1
    targets: {com_drop: 0.12, com_shift: -0.01, hand_clearance: 0.05}
  - name: approach
    action: approach
    stack: carry_g1
    targets: {contact_force: 6.0}
    exit: {done: true}
  - name: squeeze
    action: squeeze
    stack: carry_g1
    exit: {all: [{timeout: 1.0}, {force_above: 15.0}]}
  - name: lift
    action: lift
    stack: carry_g1
    # From the held point's reference height (as carry_box), not from the palms'.
    targets: {lift_from_reference: true}
  # The pelvis upright (weight 1) from here on: without it the G1 stood up bent over (pelvis
  # pitched 36 degrees forward, hips flexed 68) and rolled its pelvis 40 degrees at the
  # first step; with it the pelvis stays within 5 degrees of upright until the walk.
  - name: stand_up
    action: stand_up
    stack: carry_g1_upright
    targets: {com_drop: 0.05, carry_height: 0.55, carry_reach: 0.28}
  # Still, with the box: the identification converges; it is frozen while walking.
  - {name: hold, action: stand, stack: carry_g1_upright, duration: 2.0}
  # Backwards, away from the pick post: six steps of 5 cm, slower than the forward walk's
  # (as the step back of carry_box_g1).
  - name: back
    action: walk
    stack: carry_g1_upright
    targets: {goal: [-0.3, 0.0, 0.0], step_duration: 1.0, double_support_ratio: 0.3}
    exit: {done: true}
  # On the spot, a quarter turn to the left in nine steps (0.2 rad at most).
  - name: turn
    action: walk
    stack: carry_g1_upright
    targets: {goal: [0.0, 0.0, 1.5708], step_duration: 1.0, double_support_ratio: 0.3}
    exit: {done: true}
  - name: walk
    action: walk
    stack: carry_g1_upright
    targets: {goal_from_place: [0.0, -0.28]}
    exit: {done: true}
  - name: adjust
    action: walk
    stack: carry_g1_upright
    targets: {goal_from_place: [0.0, -0.28]}
    exit: {done: true}
  # 2.0 s (tuned before the set-down filter): at 2.5 s the released arms' bounce let the
  # touch-down detection fire 1.5 cm above the stand and the box was dropped 5.6 cm off its
  # target (3.5 s: 10 cm). The set-down filter (controller.set_down_filter, on by default)
  # is needed here: with the load as measured, the arms' bounce at the place's start passed
  # for a touch-down (load 0 with the box 3 cm above the stand).
  - name: place
    action: place
    stack: carry_g1_upright
    duration: 2.0
    targets: {com_drop: 0.07}
  - name: release
    action: release
    stack: carry_g1_upright
    duration: 1.0
    targets: {release_distance: 0.06}
  # Hands home and CoM up, then five steps backwards (0.2 m), away from the place stand;
  # slower than the walk's (1.0 s, the default 30 % double support; at 0.7 s the ZMP reached
  # the outer sole edge in the first single support, min margin 0.0 cm, now 1.5 cm).
  - name: step_back
    action: step_back
    stack: carry_g1_upright
    duration: 3.0
    targets: {goal: [-0.2, 0.0, 0.0], step_duration: 1.0, double_support_ratio: 0.3}
settle_time: 1.0
