# Squatting to pick a box up: the CoM height is tracked too (set com.target z),
# the waist height is left to the CoM (removed), and the torso stays upright.
extends: stand
override:
  com: {mask: [true, true, true]}
remove: [waist]
