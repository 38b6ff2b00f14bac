# Talos squats by 18 cm (CoM height), holds, and stands up again; no object.
#   wbc run squat
name: squat
description: lower the CoM by 18 cm, hold, stand up (ZMP regulated on the support centre)
controller:
  # The pelvis free (tasks/carry.yaml holds it upright, for carry_box's walk).
  stack_override: {pelvis: {weight: 0.0}}
  identification: false
phases:
  - {name: stand, action: stand, duration: 0.5}
  - {name: squat, action: squat, targets: {com_drop: 0.18, com_shift: -0.02}}
  - {name: hold, action: stand, duration: 1.0}
  - {name: stand_up, action: stand_up}
settle_time: 1.0
