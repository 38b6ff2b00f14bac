# Unitree G1 squats, grasps a light box by squeezing it between its rubber hands (friction
# only, no weld), lifts it while identifying its mass and CoG from the wrist sensors, stands
# up and holds it for 2 s: lift_box scaled to the G1 (pelvis ~0.78 m, arms ~0.45 m).
#   wbc run lift_box_g1 --set world.object.mass=3
name: lift_box_g1
description: G1 squats, grasps a 2 kg box by squeezing, lifts with identification, stands up and holds
robot: g1
world:
  stands:
    - {name: pick, size: [0.16, 0.18, 0.3], position: [0.3, 0.0, 0.15]}
  object:                      # the truth: hidden from the controller
    size: [0.18, 0.22, 0.18]   # [m] x (depth), y (width, between the palms), z
    mass: 2.0                  # [kg]
    friction: 1.2
    position: [0.3, 0.0, 0.39]  # [m] centre, resting on the pick stand
controller:
  # The IK's weights and joint speeds are the G1 stacks' (tasks/carry_g1.yaml, the reasons
  # there), the squeeze the G1's (robots/g1.yaml); the rest of this block as
  # scenarios/carry_box_g1.yaml, each reason commented there. Before (a stiffer posture alone, 30 N): the squeeze and lift rocked toe to heel
  # (the ZMP at the sole edges for 80-95 % of them), slip 1.9-3 cm, and an empty box fell.
  # position-controlled arms pushed by the squeeze torques: the grasp impedance gains
  # (wbc/control/arm_impedance.py, sized for Talos) shake the light G1 arms and it falls
  arm_torque_joints: 0
  leg_feedforward: true
  weight_blend_s: 1.5
  # Tuned before carry_box's defaults: the IK's hand targets at once, the CoM integral at
  # 1/s (carry_box_g1: 0.3 as the default).
  ik_hand_speed: 0.0
  stabilizer: {com_integral_gain: 1.0}
phases:
  - {name: stand, action: stand, stack: carry_g1, duration: 0.5}
  - name: squat
    action: squat
    stack: carry_g1
    targets: {com_drop: 0.12, com_shift: -0.01, hand_clearance: 0.05}
  - name: approach
    action: approach
    stack: carry_g1
    targets: {contact_force: 6.0}
    exit: {done: true}
  - name: squeeze
    action: squeeze
    stack: carry_g1
    exit: {all: [{timeout: 1.0}, {force_above: 15.0}]}
  - name: lift
    action: lift
    stack: carry_g1
    targets: {lift_from_reference: true}
  # The pelvis upright from the stand-up on (as carry_box_g1).
  - name: stand_up
    action: stand_up
    stack: carry_g1_upright
    targets: {com_drop: 0.05, carry_height: 0.55, carry_reach: 0.28}
  - {name: hold, action: stand, stack: carry_g1_upright, duration: 2.0}
