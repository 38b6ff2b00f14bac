# Squatting to pick a box up: the CoM height is tracked too (set com.target z),
# the waist keeps its xy over the feet, and the torso stays upright.
extends: stand
override:
  com: {mask: [true, true, true]}
  waist: {mask: [true, true, false], weight: 0.1}
