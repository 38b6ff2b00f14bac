# Talos walks 1.2 m forward (nine landings, 0.9 s each) with no object: the gait of wbc.gait
# (analytic CoM, eqs. 16-20) with DCM feedback, kinematic IK on the reference model, PD joints.
#   wbc run walk
name: walk
description: lower the CoM by 7 cm and walk 1.2 m forward in nine steps
# The pelvis free (tasks/carry.yaml holds it upright, for carry_box's walk with a box).
controller: {identification: false, stack_override: {pelvis: {weight: 0.0}}}
phases:
  - {name: stand, action: stand, duration: 0.5}
  - {name: lower, action: squat, duration: 1.5, targets: {com_drop: 0.07}}
  - name: walk
    action: walk
    targets: {goal: [1.2, 0.0, 0.0], max_step_length: 0.15, step_duration: 0.9, double_support_ratio: 0.3}
    exit: {done: true}
settle_time: 1.0
