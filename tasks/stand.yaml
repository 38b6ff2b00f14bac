# Standing on both feet: the base of the other stacks.
# Level 0 keeps the CoM over the feet; level 1 holds the waist height and an
# upright torso; level 2 pulls the joints to the nominal posture and damps.
solver: proxqp
constraints:
  - {name: contact, type: contact, frames: [left_sole, right_sole], gain: 0.5}
  - {name: joint_limits, type: joint_limits, gain: 0.5, margin: 0.0}
  - {name: velocity_limits, type: velocity_limits, default: 5.0}
  - {name: support_polygon, type: support_polygon, margin: 0.02, gain: 0.5}
levels:
  - - {name: com, type: com, gain: 0.5, mask: [true, true, false]}
  - - {name: waist, type: waist, frame: pelvis, gain: 0.5, mask: [false, false, true]}
    - {name: torso, type: orientation, frame: torso, gain: 0.5, weight: 1.0}
  - - {name: posture, type: posture, gain: 0.1, weight: 0.01}
    - {name: damping, type: damping, weight: 1.0e-6}
