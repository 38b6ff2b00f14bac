# The carry controller's stack (wbc.control.carry_ik.CarryIK): what a phase with
# `stack: carry` solves, on the reference model, integrated from tick to tick. The controller
# sets targets on the tasks by role name (docs/tasks.md, "Roles"); weights, gains and
# levels are this file's.
#   hard   both soles (contact placements moved each tick to the planned sole poses, the
#          swing foot included), joint position and velocity limits, the joints the
#          controller holds (held_joints: arms under impedance, or frozen while walking);
#   0      balance: the CoM (the object-augmented CoM of eq. 16 once the controller gives
#          the identified object as the payload), never traded against the arms or posture;
#   1      grasp-point positions, palm-normal and wrist-axis alignment, torso and pelvis
#          upright, the waist (the paper's waist shift), and the nominal posture and a
#          damping as weak regularisers.
# Palms, wrist axes and the waist count only while the controller gives them a target
# (their weight here is the weight they then have).
# Why the posture is not a level of its own: measured, a posture level below the hands gets
# no free dimension (level 1 has rank 15 of 23, and the velocity limits active at level 1
# are frozen for the levels below), so the redundancy drifted (posture error 2.5 rad after
# 2 s of moving hands and CoM); and undamped, level 1 is near-singular (hands + torso
# orientation with the CoM fixed: smallest singular value 0.09), so 1 mm of hand error asked
# for 3 rad/s at the elbows. The posture inside level 1 damps those directions.
# Gains 1 remove the error in one tick.
method: hierarchical
payload: {frame: left_hand, point: [0.0, 0.0, 0.0], mass: 0.0}
constraints:
  - {name: contact, type: contact, frames: [left_sole, right_sole], gain: 1.0}
  - {name: joint_limits, type: joint_limits, gain: 0.5, margin: 0.0}
  - {name: velocity_limits, type: velocity_limits, default: 5.0}
  - {name: held_joints, type: held_joints}
levels:
  - - {name: com, type: com, gain: 1.0, augmented: true}
  - - {name: left_hand, type: position, frame: left_hand, gain: 1.0, weight: 30.0}
    - {name: right_hand, type: position, frame: right_hand, gain: 1.0, weight: 30.0}
    - {name: left_palm, type: axis_align, frame: left_hand, axis: [1, 0, 0], gain: 1.0, weight: 1.0}
    - {name: right_palm, type: axis_align, frame: right_hand, axis: [1, 0, 0], gain: 1.0, weight: 1.0}
    - {name: left_wrist_axis, type: axis_align, frame: left_hand, axis: [0, 0, 1], gain: 1.0, weight: 0.5}
    - {name: right_wrist_axis, type: axis_align, frame: right_hand, axis: [0, 0, 1], gain: 1.0, weight: 0.5}
    - {name: torso, type: orientation, frame: torso, rpy: [0.0, 0.0, 0.0], gain: 1.0, weight: 1.0}
    # upright: left free, the pelvis pitched 0.78 rad back with the torso joint on its stop,
    # and walking drove the hip yaw joints into their limits (docs/results.md)
    - {name: pelvis, type: orientation, frame: pelvis, rpy: [0.0, 0.0, 0.0], gain: 1.0, weight: 1.0}
    - {name: waist, type: position, frame: pelvis, gain: 1.0, weight: 100.0, mask: [true, true, false]}
    - {name: posture, type: posture, gain: 1.0, weight: 0.01}
    - {name: damping, type: damping, weight: 1.0e-4}
