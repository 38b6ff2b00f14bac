# lift_box_g1 (G1 squats, squeezes a 2 kg box off its stand, lifts it identifying its mass,
# stands up), then walks 7 x 0.15 m forward, places the box on a second stand, releases it
# and steps back.
#   wbc run carry_box_g1 --set world.object.mass=3
# Status: the lift part succeeds; the walk does not (the box slides out of the hands in the
# first steps and the feet barely advance, docs/results.md ## G1).
name: carry_box_g1
description: G1 squats, grasps a 2 kg box by squeezing, lifts with identification, walks 1.05 m, places, releases
robot: g1
world:
  floor_friction: 1.0
  stands:
    - {name: pick, size: [0.16, 0.18, 0.3], position: [0.3, 0.0, 0.15]}
    - {name: place, size: [0.16, 0.18, 0.36], position: [1.35, 0.0, 0.18]}
  object:                      # the truth: hidden from the controller
    size: [0.18, 0.22, 0.18]   # [m] x (depth), y (width, between the palms), z
    mass: 2.0                  # [kg]
    com_offset: [0.0, 0.0, 0.0]
    friction: 1.2
    position: [0.3, 0.0, 0.39]  # [m] centre, resting on the pick stand
perception:
  place_position: [1.35, 0.0, 0.46]   # [m] box centre above the place stand (top at 0.36)
controller:
  rate_hz: 200.0
  physics_dt: 0.001
  engine: placo
  compensation: augmented_com    # none | waist_shift | augmented_com
  identification: true
  stabilizer: {enabled: false, foot_damping: false, zmp_gain: 0.3, cutoff_hz: 4.0, max_offset: 0.02}
  ft: {cutoff_hz: 15.0, noise: {force_std: 0.0, torque_std: 0.0}}
  wrist_pitch: 0.3   # [rad] forearm above horizontal
  # position-controlled arms pushed by the squeeze torques: the grasp impedance gains
  # (wbc/control/arm_impedance.py, sized for Talos) shake the light G1 arms and it falls
  arm_torque_joints: 0
  # a stiffer posture task keeps the IK off the waist pitch limit (+-0.52 rad) in the squat,
  # where it otherwise twists the waist roll and hip yaw and rocks the robot
  weights: {posture: 0.1}
  squeeze: {force: 30.0, gain: 2.0, integral_limit: 0.5, preload: 0.005, approach_speed: 0.06, max_offset: 0.04, compliance: 0.0}
  hand: {palm_axis: [0.0, -1.0, 0.0], right_palm_axis: [0.0, 1.0, 0.0], palm_depth: 0.058}   # the studs of robots/g1.yaml hand_pad
phases:
  - {name: stand, action: stand, stack: carry, duration: 0.5}
  - name: squat
    action: squat
    stack: squat
    duration: 3.0
    targets: {com_drop: 0.12, com_shift: -0.01, hand_clearance: 0.05, grasp_offset: [0.0, 0.0, 0.0]}
  - name: approach
    action: approach
    stack: carry
    targets: {contact_force: 6.0}
    exit: {done: true}
    max_duration: 3.0
  - name: squeeze
    action: squeeze
    stack: carry
    duration: 1.0
    exit: {all: [{timeout: 1.0}, {force_above: 15.0}]}
    max_duration: 4.0
  - name: lift
    action: lift
    stack: carry
    duration: 1.5
    targets: {lift_height: 0.05}
    exit: {all: [{timeout: 1.5}, {any: [{lifted: true}, {timeout: 3.0}]}]}
    max_duration: 4.0
  - name: stand_up
    action: stand_up
    stack: carry
    duration: 3.0
    targets: {com_drop: 0.05, carry_height: 0.55, carry_reach: 0.28}
  - {name: hold, action: stand, stack: carry, duration: 1.0}
  - name: walk
    action: walk
    stack: carry
    targets: {steps: 7, step_length: 0.15, step_duration: 0.8, double_support_ratio: 0.3, step_height: 0.03}
    exit: {done: true}
  - name: place
    action: place
    stack: carry
    duration: 2.5
    targets: {com_drop: 0.07}
  - name: release
    action: release
    stack: carry
    duration: 1.0
    targets: {release_distance: 0.06}
  - name: step_back
    action: step_back
    stack: carry
    duration: 3.0
    targets: {steps: 2, step_length: -0.15, step_duration: 0.8}
settle_time: 1.0
