# Stand still for 10 s: joint targets = the nominal posture, PD in MuJoCo at 1 kHz.
# wbc run scenarios/stand.yaml              (Talos)
# wbc run stand --set robot=g1              (G1)
name: stand
description: hold the nominal posture on flat ground; the ankle sensors give the ZMP
robot: talos
duration: 10.0        # [s]
control_rate: 1000.0  # [Hz]
physics_dt: 0.001     # [s]
world:
  floor_friction: 1.0
sensors: {}           # noise, bias, dropout: off
fall:
  min_height_ratio: 0.5
  max_tilt: 0.8       # [rad]
