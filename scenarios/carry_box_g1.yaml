# Unitree G1 squats, squeezes a 2 kg box off a narrow post (friction only, no weld), lifts it
# while identifying its mass from the wrist sensors, stands up with its pelvis upright, holds,
# walks 1.1 m forward over the post to a second stand, places the box on it, lets go and
# stands. See docs/results.md, "G1".
#   wbc run carry_box_g1
# The G1's soles are 7 cm wide: a 2 cm ZMP margin leaves the measured ZMP a 3 cm band in
# single support. What made the walk work (docs/results.md "G1", "Walking on 7 cm soles"):
# the legs' feed-forward of the gait's planned CoM acceleration, the DCM feedback measured
# against the support, joint speed bounds in the IK, a hand task that wins over the wrist
# axis, and, with the arms frozen for the walk, hand targets where the IK holds the hands.
name: carry_box_g1
description: G1 squats, grasps a 2 kg box by squeezing, lifts with identification, walks 1.1 m, places, releases
robot: g1
world:
  stands:
    # A 5 cm wide post: the robot walks on over it after the lift (the legs' collision hulls
    # start 6.4 cm either side of the middle), so no side step is needed before the walk.
    - {name: pick, size: [0.16, 0.05, 0.3], position: [0.3, 0.0, 0.15]}
    # 0.40 m high: below the carried box's bottom (0.46 m); 1.45 m ahead, the feet stop 0.28 m
    # short of it (goal_from_place): a 1.13 m walk. (0.36 m high, bending down to it tilted
    # the torso past the fall detector's 0.8 rad with the stiffer hand task.)
    - {name: place, size: [0.16, 0.18, 0.40], position: [1.45, 0.0, 0.20]}
  object:                      # the truth: hidden from the controller
    size: [0.18, 0.22, 0.18]   # [m] x (depth), y (width, between the palms), z
    mass: 2.0                  # [kg]
    friction: 1.2
    position: [0.3, 0.0, 0.39]  # [m] centre, resting on the pick post
perception:
  # object_position/object_size default to the box's initial pose and size (the grasp
  # planner's perception input); never its mass or CoG.
  place_position: [1.45, 0.0, 0.495]   # [m] box centre on the place stand (top at 0.40)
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
  # Steps of 6 cm at most, 0.7 s each with 25 % double support (robots/g1.yaml, gait), that
  # end with the feet 0.28 m behind the place position (from the measured feet).
  - name: walk
    action: walk
    stack: carry_g1_upright
    targets: {goal_from_place: [-0.28, 0.0]}
    exit: {done: true}
  # Steps to the goal, twice, when the measured steps fall short of the plan.
  - name: adjust
    action: walk
    stack: carry_g1_upright
    targets: {goal_from_place: [-0.28, 0.0]}
    exit: {done: true}
  - name: adjust_again
    action: walk
    stack: carry_g1_upright
    targets: {goal_from_place: [-0.28, 0.0]}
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
