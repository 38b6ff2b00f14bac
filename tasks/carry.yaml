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
# The held object as the controller estimates it (identified mass, CoG where the hands hold
# it), in the world: fixed while the body moves under it.
payload: {mass: 0.0}
# How each held-object compensation (controller.compensation) is posed on this stack:
#   augmented_com  the balance task tracks the object-augmented CoM (eq. 16): the robot CoM
#                  goes where the robot and the box together are balanced;
#   waist_shift    the balance task carries the waist shift of eqs. 12-13 (from the wrist
#                  forces) as its offset: the body moves with its waist;
#   none           the robot CoM alone.
compensation:
  none:
    com: {augmented: false, waist_shift: false}
    support_polygon: {augmented: false}
  augmented_com:
    com: {augmented: true, waist_shift: false}
    support_polygon: {augmented: true}
  waist_shift:
    com: {augmented: false, waist_shift: true}
    support_polygon: {augmented: false}
constraints:
  - {name: contact, type: contact, frames: [left_sole, right_sole], gain: 1.0}
  - {name: joint_limits, type: joint_limits, gain: 0.5, margin: 0.0}
  - {name: velocity_limits, type: velocity_limits, default: 5.0}
  - {name: held_joints, type: held_joints}
  # The balanced CoM (the augmented one when the compensation is augmented_com) 2 cm inside
  # the hull of the soles on the ground (the controller gives the gait's contact schedule).
  # In single support it is off: the walking CoM passes between the feet (measured in
  # carry_box: 1.0-8.1 cm from the stance sole's centre line, the sole's half-width 6.2 cm);
  # the ZMP, not the CoM, has to stay over the stance sole, and the gait plans that.
  - {name: support_polygon, type: support_polygon, augmented: true, margin: 0.02, gain: 0.5, single_support: "off"}
levels:
  - - {name: com, type: com, gain: 1.0}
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
