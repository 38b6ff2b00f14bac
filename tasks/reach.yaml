# Carrying a box with both hands (Harada et al. 2005).
# The CoM level tracks the object-augmented CoM (eq. 16): the controller sets
# stack.payload.mass and .point (box CoG, in the left-hand frame) at run time,
# and the support polygon constrains the same augmented CoM. Hands sit one
# level below the balance, above the posture. The waist keeps its height only:
# its xy would fight the CoM level (the paper's waist shift is the waist
# task's offset, for controllers that shift the waist instead of the CoM).
extends: stand
payload: {frame: left_hand, point: [0.0, 0.0, 0.0], mass: 0.0}
override:
  com: {augmented: true}
  support_polygon: {augmented: true}
add:
  - {level: 1, name: left_hand, type: pose, frame: left_hand, gain: 0.5, weight: 1.0}
  - {level: 1, name: right_hand, type: pose, frame: right_hand, gain: 0.5, weight: 1.0}
