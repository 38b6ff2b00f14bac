# carry_g1 with the pelvis held upright (weight 1), from the G1's stand-up on: without it the
# G1 stood up bent over (pelvis pitched 36 degrees forward, hips flexed 68) and rolled its
# pelvis 40 degrees at the first step; with it the pelvis stays within 5 degrees of upright.
extends: carry_g1
override:
  pelvis: {weight: 1.0}
