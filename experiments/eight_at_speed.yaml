# Tracking at speed (the tracking variant): the eight of fig3_eight at 0.18 m/s (1.2 rad/s on
# 0.15 m circles, 4x fig3_eight's speed), h = 0.04 s and N = 35 (a 1.4 s horizon, as the
# CasADi pusher-slider MPC the issue names), re-solved every h on the exact plant, started on
# the reference with its own inputs. The paper's cost (9a) weighs the absolute inputs
# (u'Ru), so its plans trade tracking against push force and lag the reference by an amount
# that grows with speed; the `_du` conditions weigh the deviation from the reference's own
# quasi-static inputs instead (formulation.input_cost: deviation, as the MIQP baseline's cost).
# Every weight, tolerance and limit is fig3_eight's and the same for every condition; declared
# before the first run. Target: at most 5 mm mean error for the _du controller by real-time
# iterations.
extends: fig3_eight.yaml
name: eight_at_speed
description: >
  Eight of two 0.15 m circles, 2 laps at 1.2 rad/s (0.18 m/s, 21 s), h = 0.04 s, N = 35,
  re-solved every 0.04 s on the exact motion-cone plant; the paper's input cost against the
  deviation cost, each by IPOPT and by real-time iterations.
time_limit_s: 1800
anchors:
  ipopt_warm: &ipopt_warm
    name: ipopt
    tol: 1.0e-6
    max_iter: 1000
    options: {warm_start_init_point: "yes", mu_init: 1.0e-4, warm_start_bound_push: 1.0e-6,
              warm_start_mult_bound_push: 1.0e-6, print_level: 0}
  sqp_rti: &sqp_rti
    name: sqp
    max_iter: 2
    real_time_iteration: true
    hessian: gauss_newton
    jit: true
    options: {qpsol: hpipm, print_iteration: false, print_header: false, print_status: false,
              qpsol_options: {hpipm: {mode: speed_abs, res_g_max: 1.0e-6, res_b_max: 1.0e-6,
                                      res_d_max: 1.0e-6, res_m_max: 1.0e-6}}}
  stc: &stc {kind: qs_nlp, friction: {kind: stc, form: smooth, eps: 0.01, slack_weight: 1000}}
  stc_du: &stc_du {<<: *stc, input_cost: deviation}
task:
  # fn_max 2 N, not fig3_eight's 1 N: the first run found fn at the 1 N limit at every step on
  # every condition; the nominal push at 0.18 m/s is v / a1 = 1.17 N, so at 1 N no controller
  # can hold the speed (the quasi-static top speed is a1 fn_max = 0.154 m/s)
  limits: {fn_max: 2.0, dpy_max: 0.1, py_max: 0.045}
  horizon: {n: 35, h: 0.04}
  control_period_s: 0.04
  # heading sticking: the poses turned by the central push's sideslip, so that the reference's
  # poses and its nominal inputs are one trajectory of the model (references.py); the _tangent
  # condition keeps the paper's heading along the path
  reference: {kind: eight, radius_m: 0.15, laps: 2, angular_velocity_radps: 1.2,
              heading: sticking}
  initial_control: feasible
conditions:
  - name: nlp_stc
    formulation: *stc
    solver: *ipopt_warm
  - name: nlp_stc_rti
    formulation: *stc
    solver: *sqp_rti
    initial_solver: *ipopt_warm
  - name: nlp_stc_du
    formulation: *stc_du
    solver: *ipopt_warm
  - name: nlp_stc_du_rti
    formulation: *stc_du
    solver: *sqp_rti
    initial_solver: *ipopt_warm
  - name: nlp_stc_du_rk4_rti          # one RK4 step per interval (Euler's own error is ~R w h / 2)
    formulation: {<<: *stc_du, integrator: rk4}
    solver: *sqp_rti
    initial_solver: *ipopt_warm
  - name: nlp_stc_du_rti_tangent      # the paper's heading: poses and nominal inputs disagree
    formulation: *stc_du
    solver: *sqp_rti
    initial_solver: *ipopt_warm
    task: {reference: {heading: tangent}}
report:
  baseline: nlp_stc
  paper: {nlp_stc: null}
  metrics: [tracking_error_mean_m, tracking_error_max_m, cross_track_error_mean_m,
            along_track_error_mean_m, final_error_m, solve_time_median_s, solve_time_p90_s,
            solve_fail_count]
