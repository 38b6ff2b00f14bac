# Talos squats, grasps a box by squeezing it (friction only), lifts it while identifying its
# mass and CoG from the wrist sensors, stands up and holds it for 2 s: the part of carry_box
# that works today, and the one the compensation ablation is measured on.
#   wbc run lift_box --set world.object.mass=15 --set controller.compensation=none
name: lift_box
description: squat, grasp by squeezing, lift with identification, stand up and hold (no walk)
world:
  stands:
    - {name: pick, size: [0.2, 0.25, 0.375], position: [0.45, 0.0, 0.1875]}
    - {name: place, size: [0.2, 0.25, 0.55], position: [1.5, 0.0, 0.275]}
  object:                      # the truth: hidden from the controller
    size: [0.25, 0.35, 0.25]   # [m] x (depth), y (width, between the palms), z
    position: [0.45, 0.0, 0.5]  # [m] centre, resting on the pick stand
perception:
  # object_position/object_size default to the box's initial pose and size (the grasp
  # planner's perception input); never its mass or CoG.
  place_position: [1.5, 0.0, 0.68]   # [m] box centre above the place stand (top at 0.55)
controller:
  # The pelvis free (tasks/carry.yaml holds it upright, for carry_box's walk): this
  # scenario's lift and its load check (eq. 11) were measured with it free.
  stack_override: {pelvis: {weight: 0.0}}
  squeeze: {force: 110.0}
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
    targets: {com_drop: 0.07, carry_height: 0.75, carry_reach: 0.38}
  - {name: hold, action: stand, duration: 2.0}
