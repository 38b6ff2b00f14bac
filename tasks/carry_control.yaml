# The carry controller's IK (wbc.control.wbc_ik.WbcCarryIK, `controller.engine: wbc`),
# on the reference model, integrated from tick to tick:
#   hard   feet (contacts moved each tick to the planned sole poses, swing foot included),
#          joint position and velocity limits, joints held by follow_joints (added in code);
#   0      balance: the CoM (augmented with the identified box once the controller sets the
#          payload), never traded against the arms or the posture;
#   1      grasp-point positions, palm-normal and wrist-axis alignment, torso and pelvis upright, waist
#          xy (weight 0 unless the controller shifts the waist), and the nominal posture and
#          a damping as weak regularisers, weighted as placo's soft tasks.
# Why the posture is not a level of its own: measured, a posture level below the hands gets
# no free dimension (level 1 has rank 15 of 23, and the velocity limits active at level 1
# are frozen for the levels below), so the redundancy drifted (posture error 2.5 rad after
# 2 s of moving hands and CoM); and undamped, level 1 is near-singular (hands + torso
# orientation with the CoM fixed: smallest singular value 0.09), so 1 mm of hand error asked
# for 3 rad/s at the elbows. The posture inside level 1 damps those directions as in placo.
# No support-polygon constraint: the CoM target comes from the ZMP preview/stabilizer, which
# keeps it over the support, and a hull of both soles is wrong in single support. Gains 1
# remove the error in one tick, as placo's tasks do. The weights are IKWeights' defaults;
# WbcCarryIK rewrites them each tick from the controller's (per-phase) weights.
solver: proxqp
payload: {frame: left_hand, point: [0.0, 0.0, 0.0], mass: 0.0}
constraints:
  - {name: contact, type: contact, frames: [left_sole, right_sole], gain: 1.0}
  - {name: joint_limits, type: joint_limits, gain: 0.5, margin: 0.0}
  - {name: velocity_limits, type: velocity_limits, default: 5.0}
levels:
  - - {name: com, type: com, gain: 1.0, augmented: true}
  - - {name: left_hand, type: position, frame: left_hand, gain: 1.0, weight: 30.0}
    - {name: right_hand, type: position, frame: right_hand, gain: 1.0, weight: 30.0}
    - {name: left_palm, type: axis_align, frame: left_hand, axis: [1, 0, 0], gain: 1.0, weight: 0.0}
    - {name: right_palm, type: axis_align, frame: right_hand, axis: [1, 0, 0], gain: 1.0, weight: 0.0}
    - {name: left_wrist_axis, type: axis_align, frame: left_hand, axis: [0, 0, 1], gain: 1.0, weight: 0.0}
    - {name: right_wrist_axis, type: axis_align, frame: right_hand, axis: [0, 0, 1], gain: 1.0, weight: 0.0}
    - {name: torso, type: orientation, frame: torso, rpy: [0.0, 0.0, 0.0], gain: 1.0, weight: 1.0}
    - {name: pelvis, type: orientation, frame: pelvis, rpy: [0.0, 0.0, 0.0], gain: 1.0, weight: 0.5}
    - {name: waist, type: position, frame: pelvis, gain: 1.0, weight: 0.0, mask: [true, true, false]}
    - {name: posture, type: posture, gain: 1.0, weight: 0.01}
    - {name: damping, type: damping, weight: 1.0e-4}
