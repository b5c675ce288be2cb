# What sets NLP-STC's tracking error on the eight (14 mm in fig3_eight, nearly all of it
# across the path, inside each circle). Three suspects, one axis each:
# - the discretisation: (9b) steps the dynamics with explicit Euler over h = 0.3 s, during
#   which the slider turns by about 0.09 rad; `integrator: rk4` takes one RK4 step per
#   interval (the input still held);
# - the open-loop drift between solves: the first input held for 0.1 s instead of h, then
#   re-solved from the measured state (h unchanged);
# - the cost: (9a) penalises the absolute inputs with R = 0.5 diag(1, 1, 0.01) against
#   Q = 10 diag(3, 3, 0.1, 0); the `_r0.1` conditions divide R by 10.
extends: fig3_eight.yaml
name: fig3_eight_tracking
description: >
  As fig3_eight, NLP-STC with explicit Euler (9b) or an RK4 step, re-solved every 0.3 s (= h)
  or every 0.1 s, with the paper's input weights R or R / 10.
anchors:
  ipopt_warm: &ipopt_warm
    name: ipopt
    tol: 1.0e-6
    max_iter: 1000
    options: {warm_start_init_point: "yes", mu_init: 1.0e-4, warm_start_bound_push: 1.0e-6,
              warm_start_mult_bound_push: 1.0e-6, print_level: 0}
  stc: &stc {kind: qs_nlp, friction: {kind: stc, form: smooth, eps: 0.01, slack_weight: 1000}}
  r_tenth: &r_tenth {weights: {q: [30.0, 30.0, 1.0, 0.0], q_n: [6000.0, 6000.0, 200.0, 0.0],
                               r: [0.05, 0.05, 0.0005]}}
conditions:
  - name: nlp_stc_euler_period0.3_r0.1
    formulation: *stc
    solver: *ipopt_warm
    task: *r_tenth
  - name: nlp_stc_rk4_period0.3_r0.1
    formulation: {<<: *stc, integrator: rk4}
    solver: *ipopt_warm
    task: *r_tenth
  # the paper's controller and the best one above against the MuJoCo plant (its defaults are
  # fig3_eight_mujoco.yaml's parameters)
  - name: nlp_stc_euler_period0.3_mujoco
    formulation: *stc
    solver: *ipopt_warm
    task: {plant: {kind: mujoco}}
  - name: nlp_stc_rk4_period0.3_r0.1_mujoco
    formulation: {<<: *stc, integrator: rk4}
    solver: *ipopt_warm
    task: {<<: *r_tenth, plant: {kind: mujoco}}
  # the paper's controller on MuJoCo with one plant parameter changed at a time: which of
  # MuJoCo's differences from the exact plant makes it track better there?
  - name: nlp_stc_euler_period0.3_mujoco_pusher1mm
    formulation: *stc
    solver: *ipopt_warm
    task: {plant: {kind: mujoco, pusher_radius_m: 0.001}}
  - name: nlp_stc_euler_period0.3_mujoco_gain5000
    formulation: *stc
    solver: *ipopt_warm
    task: {plant: {kind: mujoco, pusher_gain: 5000.0}}
  - name: nlp_stc_euler_period0.3_mujoco_stiff
    formulation: *stc
    solver: *ipopt_warm
    task: {plant: {kind: mujoco, solref: [0.002, 1.0]}}
  - name: nlp_stc_euler_period0.3_mujoco_grid9
    formulation: *stc
    solver: *ipopt_warm
    task: {plant: {kind: mujoco, support_grid: 9}}
  # the exact plant with MuJoCo's measured limit surface (c = 0.057 m; the model keeps
  # 0.034 m): is that mismatch what flips the order on MuJoCo?
  - name: nlp_stc_euler_period0.3_mujoco_pyramidal
    formulation: *stc
    solver: *ipopt_warm
    task: {plant: {kind: mujoco, cone: pyramidal}}
  - name: nlp_stc_euler_period0.3_c0.057
    formulation: *stc
    solver: *ipopt_warm
    task: {plant: {kind: motion_cone, substep_s: 0.005, limit_surface_c_m: 0.057}}
  - name: nlp_stc_rk4_period0.3_r0.1_c0.057
    formulation: {<<: *stc, integrator: rk4}
    solver: *ipopt_warm
    task: {<<: *r_tenth, plant: {kind: motion_cone, substep_s: 0.005, limit_surface_c_m: 0.057}}
grids:
  - name: "nlp_stc_{formulation.integrator}_period{task.control_period_s}"
    base:
      formulation: *stc
      solver: *ipopt_warm
    axes:
      formulation.integrator: [euler, rk4]
      task.control_period_s: [0.3, 0.1]
report:
  baseline: nlp_stc_euler_period0.3
  # fig3_eight's paper figure belongs to its nlp_stc condition, which this study does not have
  # (found by the check that report.paper names conditions; it was never shown here)
  paper: {nlp_stc: null}
  # prediction_error_mean_m: the plan's position one control period ahead against the plant's
  # (the model's error); plan_error_mean_m: the same prediction against the reference (what
  # the optimiser aims for); cross_track_error_mean_m: the signed error across the path,
  # positive inside the turn; along_track_error_mean_m: along it, positive ahead
  metrics: [tracking_error_mean_m, tracking_error_max_m, final_error_m, cross_track_error_mean_m,
            along_track_error_mean_m, prediction_error_mean_m, plan_error_mean_m, mode_agreement,
            solve_time_median_s, solve_time_p90_s]
