# lift_box with the box held farther in front, for the compensation ablation (paper Fig. 8):
# the same squat, squeeze and lift, then the box is brought out to a longer reach (0.47 m from the
# support centre) and higher (0.9 m: held lower, the compensated modes bend the torso too far) for the
# hold, where eq. 11 puts the uncompensated load limit within what the grasp holds. The
# squeeze force (180 N per hand) and the box friction (1.5) are raised so that the grasp holds
# about 55 kg by friction (2 x 180 N x 1.5): a box slipping out must not decide the ablation.
#   wbc sweep lift_box_far --grid world.object.mass=0,5,10,15,20,22.5,25 \
#       --grid controller.compensation=none,waist_shift,augmented_com --jobs 4   # docs/results.md
name: lift_box_far
description: lift_box with the box held at a long reach (compensation ablation, Fig. 8)
world:
  stands:
    - {name: pick, size: [0.2, 0.25, 0.375], position: [0.45, 0.0, 0.1875]}
    - {name: place, size: [0.2, 0.25, 0.55], position: [1.5, 0.0, 0.275]}
  object:                      # the truth: hidden from the controller
    size: [0.25, 0.35, 0.25]   # [m] x (depth), y (width, between the palms), z
    friction: 1.5
    position: [0.45, 0.0, 0.5]  # [m] centre, resting on the pick stand
robot_overrides:
  # The URDF's 78 N m at the torso joints, which the Fig. 8 ablation (docs/figures.md) and
  # tests/test_ablation.py were measured with. With robots/talos.yaml's 200 N m the 22.5 kg
  # box stays on its stand at 160-200 N of its 220 N through the lift, comes off in the
  # stand-up with a 350 N spike and the ZMP swings heel to toe (min margin -0.05 cm after
  # the lift, with augmented_com): a known problem of the heavy lift (docs/results.md).
  effort_limits: {torso_1_joint: 78.0, torso_2_joint: 78.0}
perception:
  # object_position/object_size default to the box's initial pose and size (the grasp
  # planner's perception input); never its mass or CoG.
  place_position: [1.5, 0.0, 0.68]   # [m] box centre above the place stand (top at 0.55)
controller:
  # The pelvis free (tasks/carry.yaml holds it upright, for carry_box's walk): this
  # scenario's lift and its load check (eq. 11) were measured with it free.
  stack_override: {pelvis: {weight: 0.0}}
  squeeze: {force: 180.0}
  # The IK's hand targets at once: the stand-up brings the box 0.4 m up and out in 3 s,
  # faster than the default 0.1 m/s, and with the IK's hands lagging the box slipped 3.3 cm
  # in the grasp (at once 0.04 cm).
  ik_hand_speed: 0.0
  # Not yet the lift as a hand-over (docs/results.md, "Known problems"): with it lift_box's
  # 15 kg box slid out of the palms at 107 N of the hand-over and lift_box_far fell at 22.5 kg;
  # the servos of the impedance arms stay stiff too
  handover: false
  arm_torque_pd_scale: 1.0
phases:
  - {name: stand, action: stand, duration: 0.5}
  - name: squat
    action: squat
    targets: {com_drop: 0.18, com_shift: -0.02, grasp_offset: [0.0, 0.0, 0.04]}
  - name: approach
    action: approach
    exit: {done: true}
  - name: squeeze
    action: squeeze
    exit: {all: [{timeout: 1.0}, {force_above: 45.0}]}
  - name: lift
    action: lift
    targets: {lift_height: 0.06}
  - name: stand_up
    action: stand_up
    targets: {com_drop: 0.07, carry_height: 0.9, carry_reach: 0.47}
  - {name: hold, action: stand, duration: 2.0}
