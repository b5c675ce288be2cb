# Does SNOPT (the paper's solver) fit the hardware stage's control period? (It does not: the
# rig's snopt_paper* conditions, declared to measure it, stop 0.4 s in.) This measures its
# warm-started MPC step
# offline, beside IPOPT and the real-time iterations, on the hardware controller's NLP (hw_line's
# model and weights, h = 0.3 s, N = 35). The plant is the MuJoCo plant with the simulated
# rig's physics, its offline stand-in; the reference is one lap of hw_circle's circle,
# re-solved every 0.1 s. SNOPT gets the shifted last solution as its start (primal only:
# the Drake backend passes no multipliers). Run: python -m pipeline run
# experiments/snopt_mpc_step.yaml (about 7 minutes).
name: snopt_mpc_step
description: >
  One lap of the 0.15 m circle at 0.3 rad/s on the MuJoCo plant (the rig's physics), the
  hardware controller's NLP re-solved every 0.1 s by SNOPT, IPOPT and real-time iterations,
  each warm-started.
seed: 20261216
trials: 1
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
  # the paper's controller as the paper ran it (declared 2026-12-23, before its first run):
  # SNOPT set as IFOPT's adapter sets it (ifopt_snopt/src/snopt76_adapter.cc at ae96e426:
  # major feasibility and minor feasibility 1e-3, major optimality 1e-2, iterations limit
  # 200000, all derivatives given, Verify level 3, a cold start from the given point), started
  # from the shifted last solution (primal only, as IFOPT hands SNOPT a point); the major
  # iterations limit is SNOPT's default, 1000. The derivative check's time is
  # verify_time_*_s, left out of the step times
  snopt_paper: &snopt_paper
    {name: snopt, tol: 1.0e-3, max_iter: 1000,
     options: {Major optimality tolerance: 1.0e-2, Minor feasibility tolerance: 1.0e-3,
               Iterations limit: 200000, Derivative option: 1, Verify level: 3}}

task:
  kind: qs_mpc
  slider: {side: 0.1, mass: 1.0, mu_ground: 0.4, mu_pusher: 0.3}   # as hw_line.yaml
  limits: {fn_max: 2.0, dpy_max: 0.1, py_max: 0.045}
  weights:
    q: [30.0, 30.0, 1.0, 0.0]
    q_n: [6000.0, 6000.0, 200.0, 0.0]
    r: [0.1, 0.1, 0.001]
  horizon: {n: 35, h: 0.3}
  control_period_s: 0.1
  reference: {kind: circle, radius_m: 0.15, laps: 1, angular_velocity_radps: 0.3}
  perturbation: [0.0, 0.0, 0.0, 0.0]
  initial_control: feasible
  success: {final_error_m: 0.05, workspace_m: 0.5, max_off_face_s: 5.0, slip_threshold: 1.0e-3}
  plant: {kind: mujoco}        # the simulated rig's physics (hardware/rig_profile.py defaults)

conditions:
  - name: snopt
    formulation: *stc
    solver: {name: snopt, tol: 1.0e-6, max_iter: 1000}
  - name: ipopt
    formulation: *stc
    solver: *ipopt_warm
  - name: rti
    formulation: *stc
    solver: *sqp_rti
    initial_solver: *ipopt_warm

  - name: paper_snopt
    formulation: *stc
    solver: *snopt_paper

report:
  baseline: ipopt
  metrics: [solve_time_median_s, solve_time_p90_s, solve_time_max_s, solve_fail_count,
            tracking_error_mean_m, step_iterations_median, function_time_median_s,
            function_calls_median, verify_time_median_s]
