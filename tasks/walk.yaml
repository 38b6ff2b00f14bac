# Walking: one sole stays in contact (the controller moves contact placements
# between steps with Contact.set_placement), the swing sole follows a pose task
# above the balance-critical CoM level. Swap the two with overrides for the
# other support phase: overrides={"contact": {"frames": ["right_sole"]}, ...}.
extends: stand
override:
  contact: {frames: [left_sole]}
  support_polygon: {frames: [left_sole]}
  com: {mask: [true, true, true]}
add:
  - {level: 1, name: swing_foot, type: pose, frame: right_sole, gain: 0.5, weight: 10.0}
