# Fig. 3 and 4(a) (eight) against MuJoCo instead of the exact plant: the controllers meet a model they
# were not built on (a box with mass and inertia on a grid of soft support contacts, a round
# pusher driven by a velocity actuator). Every MuJoCo parameter is here.
extends: fig3_eight.yaml
name: fig3_eight_mujoco
description: >
  As fig3_eight on the MuJoCo plant: 0.09 m box, 0.05 m high, on 5 x 5 support spheres of
  2 mm, a 5 mm round pusher, 1 ms steps.
task:
  plant:
    kind: mujoco
    timestep_s: 0.001
    support_grid: 5            # n x n support spheres under the box (near-uniform pressure)
    support_radius_m: 0.002
    slider_height_m: 0.05
    pusher_radius_m: 0.005
    pusher_gain: 2000.0        # velocity actuator, N s/m: lags 1.8 mm/s at 3.6 N (stiffer chatters)
    pusher_mass_kg: 0.5
    solref: [0.005, 1.0]       # contact time constant (s), damping ratio
    solimp: [0.95, 0.99, 0.001]
    cone: elliptic
    slip_threshold_mps: 2.0e-3 # |pusher slip along the face| above this reads as sliding
