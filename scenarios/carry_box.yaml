# Talos squats, grasps a 10 kg box by squeezing it (friction only, no weld), lifts it while
# identifying its mass and CoG from the wrist sensors, stands up, steps 0.5 m sideways
# around the pick stand, walks 1.1 m forward, places it on a second stand, lets go and
# steps 0.3 m back. Every walk is planned by wbc.gait. See docs/results.md, "The default mission".
#   wbc run carry_box
#   wbc run carry_box --set world.object.mass=15 --set world.object.com_offset=[0.04,0,0]
#   wbc run carry_box --set controller.compensation=none
name: carry_box
description: squat, grasp by squeezing, lift with identification, side-step 0.5 m, walk 1.1 m, place, release, step back 0.3 m
world:
  stands:
    # 0.15 m deep: a box with its CoG 5 cm off its centre still rests on it
    - {name: pick, size: [0.15, 0.15, 0.375], position: [0.45, 0.0, 0.1875]}
    # Lower than the carried box's bottom; 0.15 m deep so the bent knees stay clear of it.
    - {name: place, size: [0.15, 0.3, 0.45], position: [1.55, 0.5, 0.225]}
  object:                      # the truth: hidden from the controller
    size: [0.15, 0.35, 0.25]   # [m] x (depth; 0.25 touched the thighs), y (between the palms), z
    position: [0.45, 0.0, 0.5]  # [m] centre, resting on the pick stand
perception:
  # object_position/object_size default to the box's initial pose and size (the grasp
  # planner's perception input); never its mass or CoG.
  place_position: [1.55, 0.5, 0.58]   # [m] box centre on the place stand (top at 0.45)
controller:
  # Inverse statics on the soles as the legs' feed-forward: without it the stance hip sags
  # (kp 3000) and the swing foot touches down early; the 10 kg side step fell every time.
  leg_feedforward: true
  # Stiff (position-controlled) arms while walking: the grasp impedance let the box twist.
  walk_arm_position_control: true
  # The feet land ~1 cm per step off the IK's reference (short, sideways, and a stance foot
  # pivoting on its toe turned the robot by 12 degrees): each walk and the place start from
  # the measured feet, so the place stand (a world target) is met where the robot stands.
  reanchor: true
phases:
  - {name: stand, action: stand, duration: 0.5}
  # Leaning 0.3 rad forward, elbows bent (tasks/grasp.yaml): upright, the arms met the box
  # stretched to their full reach, struts that pulled it 20-30 N back as the body moved
  - name: squat
    action: squat
    stack: grasp
    targets: {com_drop: 0.18, com_shift: -0.02, lean: 0.3}
  - name: approach
    action: approach
    exit: {done: true}
  - {name: squeeze, action: squeeze}
  - name: lift
    action: lift
    # from the reference's height, not the palms' (docs/results.md, item 22)
    targets: {lift_height: 0.06, lift_from_reference: true}
  - name: stand_up
    action: stand_up
    targets: {com_drop: 0.07, carry_height: 0.75, carry_reach: 0.34}
  # Still, with the box: the identification restarts (the lift's transient biased it by 6 %)
  # and converges; it is frozen while walking (controller.identify_while_walking). The box is
  # pitched 0.2 rad (11 deg) about the grasp axis and back (tilt, wbc.control.phases.Stand):
  # from a single orientation its CoG height does not show in the wrist torques.
  - {name: hold, action: stand, duration: 5.0, targets: {tilt: 0.2}}
  # Sideways first: walking straight ahead from the grasp, the knees hit the pick stand
  # (the bent knees are 0.19-0.22 m ahead of the ankles and 0.37 m high).
  # Slow steps (1.5 s; Talos's 40 % double support): at 0.9 s the lateral weight transfer with the box
  # overshot and the robot fell (in the previous, pitched posture); at 1.2 s the measured ZMP
  # came within 1.6 cm of the outer sole edge as each single support ended, at 1.5 s 3.2 cm.
  - name: side_step
    action: walk
    targets: {goal: [0.0, 0.5, 0.0], step_duration: 1.5}
    exit: {done: true}
  # To the place stand: steps of 10 cm at most (robots/talos.yaml, gait) that end with the
  # feet 0.40 m behind the place position (from the measured feet), then a walk to correct
  # what the first one missed.
  - name: walk
    action: walk
    targets: {goal_from_place: [-0.40, 0.0]}
    exit: {done: true}
  - name: adjust
    action: walk
    targets: {goal_from_place: [-0.40, 0.0]}
    exit: {done: true}
  - name: place
    action: place
    # 4 s rather than 2.5: the body lands the box more slowly (15 kg: place margin 0.9 ->
    # 5.1 cm at 3.5 s; 15 kg with its CoG 4 cm forward 1.9 -> 2.1 cm at 4 s)
    duration: 4.0
    # 2 cm below the perceived place height, stopped at the touch-down: aimed at it, the box
    # stayed a few mm above the stand, the release dropped it from the hands (their load
    # 97 -> 0 N in 0.15 s) and the robot rocked heel to toe (release margin 0.3 -> 2.0 cm).
    # From the touch-down the hands' load is ramped to 0 over 1 s (unload_time) and the box
    # compensation is kept until the hands have let go: the stretched arms are struts
    # between the stiff legs and a box on its stand, and following the measured load the
    # body settled on the box, the CoM target moved 5 cm forward through the held box and
    # the ZMP sat at the heels (place margin 0.3 -> 4.1 cm; results.md).
    # After the touch-down the held point keeps going down at 1 cm/s (1 cm at most) while the
    # hands carry more than 10 % of the box: the 15 kg box with its CoG 4 cm forward was
    # still 32 N on the hands at the release, which dropped it (release 1.6 -> 2.9 cm).
    targets: {com_drop: 0.13, place_depth: 0.02, unload_time: 1.0, sink_speed: 0.01}
  # Slowly (2 s, 4 s): at 1 s and 3 s the measured ZMP spent 60 % and 14 % of these phases
  # within 2 cm of a sole edge while the robot re-balanced without the box; now 28 % and 1 %.
  - name: release
    action: release
    duration: 2.0
  # Hands home and CoM up, then four steps backwards (0.3 m), away from the place stand.
  - name: step_back
    action: step_back
    duration: 4.0
    targets: {goal: [-0.3, 0.0, 0.0]}
settle_time: 1.0
