# eight_at_speed against the MuJoCo plant (fig3_eight_mujoco.yaml's physics): the tracking
# variant's feed-forward meets a block it was not built on (MuJoCo's support gives a
# limit-surface ratio c of 0.057 m where the model has 0.034 m). Added on 2026-12-16 (1a0adaf) after the
# hardware trials, where the variant lost to the paper's controller on the rig's MuJoCo
# block at the paper's slow speeds; every controller parameter is eight_at_speed's.
extends: eight_at_speed.yaml
name: eight_at_speed_mujoco
description: >
  As eight_at_speed (0.18 m/s, h = 0.04 s, N = 35) on the MuJoCo plant: 0.09 m box on 5 x 5
  support spheres, a 5 mm round pusher, 1 ms steps.
task:
  plant:
    kind: mujoco
    timestep_s: 0.001
    support_grid: 5
    support_radius_m: 0.002
    slider_height_m: 0.05
    pusher_radius_m: 0.005
    pusher_gain: 2000.0
    pusher_mass_kg: 0.5
    solref: [0.005, 1.0]
    solimp: [0.95, 0.99, 0.001]
    cone: elliptic
    slip_threshold_mps: 2.0e-3
