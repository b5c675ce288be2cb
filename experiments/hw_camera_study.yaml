# A study the paper could not run: how much camera a rig needs. The circle of hw_circle.yaml
# (one lap) against the simulated rig with the tracker's latency and position noise on a grid;
# the controller and the rest of the rig as hw_line.yaml (extended). Declared before any run.
# On 2026-12-16 (46c97b5), after the first run: the grid ran the paper's controller by IPOPT, whose solves
# overran the 33 ms period and stopped 14 of the 16 trials (docs/results.md), so the grid
# compared partial laps. It now runs the two controllers that meet their deadlines here, the
# paper's NLP by real-time iterations and the tracking variant; the grid itself is unchanged.
extends: hw_line.yaml
name: hw_camera_study
description: >
  One lap of the 0.15 m circle at 0.3 rad/s, the paper's controller (real-time iterations) and
  the tracking variant against the simulated rig,
  tracker latency 0-0.2 s by position noise 0-5 mm (angle noise kept at hw_line's 5 mrad).
time_limit_s: 300

anchors:                            # as in hw_line.yaml
  ipopt_warm: &ipopt_warm
    name: ipopt
    tol: 1.0e-6
    max_iter: 1000
    options: {warm_start_init_point: "yes", mu_init: 1.0e-4, warm_start_bound_push: 1.0e-6,
              warm_start_mult_bound_push: 1.0e-6, print_level: 0}
  stc: &stc {kind: qs_nlp, friction: {kind: stc, form: smooth, eps: 0.01, slack_weight: 1000}}
  stc_track: &stc_track {kind: qs_nlp, input_cost: deviation, integrator: rk4,
                         friction: {kind: stc, form: smooth, eps: 0.01, slack_weight: 1000}}
  sqp_rti: &sqp_rti
    name: sqp
    max_iter: 2
    real_time_iteration: true
    hessian: gauss_newton
    jit: true
    options: {qpsol: hpipm, print_iteration: false, print_header: false, print_status: false,
              qpsol_options: {hpipm: {mode: speed_abs, res_g_max: 1.0e-6, res_b_max: 1.0e-6,
                                      res_d_max: 1.0e-6, res_m_max: 1.0e-6}}}
  axes: &axes
    task.rig.sim.profile.tracker.latency_s: [0.0, 0.03, 0.1, 0.2]
    task.rig.sim.profile.tracker.position_noise_m: [0.0, 3.0e-4, 2.0e-3, 5.0e-3]

task:
  reference: {kind: circle, radius_m: 0.15, laps: 1, angular_velocity_radps: 0.3}
  stage:
    safety: {workspace_x_m: [-0.4, 0.4], workspace_y_m: [-0.2, 0.5], pose_age_max_s: 0.5}
  rig:
    sim:
      profile:
        pushes: []
  success: {tracking_error_mean_m: 0.019}   # the paper's circle

conditions: []
grids:
  - name: "rti_latency{task.rig.sim.profile.tracker.latency_s}-noise{task.rig.sim.profile.tracker.position_noise_m}"
    base:
      formulation: *stc
      solver: *sqp_rti
      initial_solver: *ipopt_warm
    axes: *axes
  - name: "track_latency{task.rig.sim.profile.tracker.latency_s}-noise{task.rig.sim.profile.tracker.position_noise_m}"
    base:
      formulation: *stc_track
      solver: *sqp_rti
      initial_solver: *ipopt_warm
      task: {reference: {heading: sticking}}
    axes: *axes

report:
  figures: [camera.png]   # drawn from these rows by `make reproduce`
  metrics: [tracking_error_mean_m, tracking_error_max_m, estimation_error_mean_m,
            measurement_age_mean_s, compute_time_mean_s, deadline_misses]
