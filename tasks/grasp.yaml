# The squat before a grasp: the carry's stack, with the elbows bent. Stretched, the arms
# met the box at their full reach (1 mm of slack): a strut between the legs and the box,
# whose weak direction turned the joints' friction and the body's motion into 20-30 N on
# the box while it rested on its stand.
extends: carry
add:
  # gain 0.004 a tick (time constant 1.25 s at 200 Hz): the elbows come to their target
  # over the squat; at 0.05 they swung at the velocity limit and the ZMP jumped 12 cm
  - {level: 1, name: elbows, type: posture, joints: [arm_left_4_joint, arm_right_4_joint], targets: {arm_left_4_joint: -1.0, arm_right_4_joint: -1.0}, gain: 0.015, weight: 5.0}
