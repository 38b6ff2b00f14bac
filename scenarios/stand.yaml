# Stand still for 10 s: one `stand` phase whose IK holds the nominal posture (only the CoM
# and the posture tasks count: the hands, palms, torso, pelvis and waist weigh 0), no
# feedback, no feed-forward; joint PD in MuJoCo at 1 kHz, controller at 200 Hz.
#   wbc run stand                     (Talos: success, min ZMP margin 9.17 cm)
#   wbc run stand --set robot=g1      (G1: success, min ZMP margin 8.60 cm)
name: stand
description: hold the nominal posture on flat ground; the ankle sensors give the ZMP
controller:
  identification: false
  gravity_feedforward: false
  stabilizer: {com_integral_gain: 0.0}
  stack_override:
    left_hand: {weight: 0.0}
    right_hand: {weight: 0.0}
    left_palm: {weight: 0.0}
    right_palm: {weight: 0.0}
    left_wrist_axis: {weight: 0.0}
    right_wrist_axis: {weight: 0.0}
    torso: {weight: 0.0}
    pelvis: {weight: 0.0}
    waist: {weight: 0.0}
phases:
  - {name: stand, action: stand, duration: 10.0}
settle_time: 0.0
