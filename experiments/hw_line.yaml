# Fig. 4(b) (paper section 4.2, hardware): the NLP-STC controller in real time against a rig,
# pushing a square metal block along a straight line, with an external push part-way. Run
# against the simulated rig (hardware.sim_rig) by default. Everything below was declared before
# the first run.
name: hw_line
description: >
  Straight line of 0.5 m at 0.05 m/s; the paper's controller (h = 0.3 s, N = 35, R reduced to
  0.1 diag(1, 1, 0.01)) re-solved every 1/30 s (the camera's rate) against the simulated rig
  (block 0.1 m, 1 kg, ground friction 0.4; tracker 30 Hz, 30 ms latency, 0.3 mm noise), one push.
seed: 20261216
trials: 1
time_limit_s: 300

anchors:
  ipopt_warm: &ipopt_warm         # as fig3_line.yaml's nlp_stc
    name: ipopt
    tol: 1.0e-6
    max_iter: 1000
    # on 2026-12-17 (c01758e), after the first rig runs: compiled (JIT) functions, as the real-time
    # iterations have had from the start; the same iterates, 1.28x faster a solve offline
    jit: true
    options: {warm_start_init_point: "yes", mu_init: 1.0e-4, warm_start_bound_push: 1.0e-6,
              warm_start_mult_bound_push: 1.0e-6, print_level: 0}
  stc: &stc {kind: qs_nlp, friction: {kind: stc, form: smooth, eps: 0.01, slack_weight: 1000}}
  # the paper's controller as the paper ran it (declared 2026-12-24, before its first rig run):
  # SNOPT set as IFOPT's adapter sets it (snopt_mpc_step.yaml's snopt_paper), started from the
  # shifted last solution, but without Verify level 3: that derivative check runs inside every
  # solve and costs 0.59 s a step here, where it goes through Drake and Python. Offline, with the
  # check apart, its step takes 42 / 84 / 150 ms (median / p90 / max; snopt_mpc_step at
  # 5edd2f8) against the 33 ms period: declared to measure what the rig makes of that
  snopt_paper: &snopt_paper
    {name: snopt, tol: 1.0e-3, max_iter: 1000,
     options: {Major optimality tolerance: 1.0e-2, Minor feasibility tolerance: 1.0e-3,
               Iterations limit: 200000, Derivative option: 1, Verify level: 0}}
  # the tracking variant (eight_at_speed.yaml): R weighs the inputs' deviation from the
  # reference's own push, one RK4 step per interval; by real-time iterations
  # the variant's second form (see its conditions): the deviation cost with Euler steps
  stc_track_c: &stc_track_c {kind: qs_nlp, input_cost: deviation,
                             friction: {kind: stc, form: smooth, eps: 0.01, slack_weight: 1000}}
  stc_track: &stc_track {kind: qs_nlp, input_cost: deviation, integrator: rk4,
                         friction: {kind: stc, form: smooth, eps: 0.01, slack_weight: 1000}}
  # the real-time iteration scheme (as fig3_line.yaml's nlp_stc_rti): 2 SQP iterations per
  # step, Gauss-Newton Hessian, HPIPM, JIT; its first plan from the IPOPT controller's solve
  sqp_rti: &sqp_rti
    name: sqp
    max_iter: 2
    real_time_iteration: true
    hessian: gauss_newton
    jit: true
    options: {qpsol: hpipm, print_iteration: false, print_header: false, print_status: false,
              qpsol_options: {hpipm: {mode: speed_abs, res_g_max: 1.0e-6, res_b_max: 1.0e-6,
                                      res_d_max: 1.0e-6, res_m_max: 1.0e-6}}}
  sqp_rti1: &sqp_rti1 {<<: *sqp_rti, max_iter: 1}   # the classic RTI: one SQP iteration a step

task:
  kind: hw_pushing
  slider: {side: 0.1, mass: 1.0, mu_ground: 0.4, mu_pusher: 0.3}   # the controller's model
  limits: {fn_max: 2.0, dpy_max: 0.1, py_max: 0.045}
  weights:
    q: [30.0, 30.0, 1.0, 0.0]           # as the simulations
    q_n: [6000.0, 6000.0, 200.0, 0.0]
    r: [0.1, 0.1, 0.001]                # the paper's hardware R = 0.1 diag(1, 1, 0.01)
  horizon: {n: 35, h: 0.3}
  reference: {kind: line, length_m: 0.5, speed_mps: 0.05}
  initial_control: feasible
  stage:
    period_s: 0.0333333333          # 30 Hz, the camera's rate (rig clock)
    standoff_m: 0.02
    approach_speed_mps: 0.05
    contact_tol_m: 0.002
    contact_lost_m: 0.01
    retract_m: 0.05
    safety:
      workspace_x_m: [-0.3, 0.8]
      workspace_y_m: [-0.3, 0.3]
      speed_max_mps: 0.2
      accel_max_mps2: 1.0
      pose_age_max_s: 0.25
      solve_failures_max: 5
      deadline_misses_max: 10
  rig:
    kind: sim                       # or dds (--rig dds): a ROS 2 rig on the network
    domain: 42
    namespace: stc
    dds: {loopback: false, pusher_radius_m: 0.005}
    sim:
      pusher_start_m: 0.05          # behind the pushed face at the start
      profile:
        time_scale: 1.0
        watchdog_s: 0.2
        pusher: {time_constant_s: 0.05, speed_max_mps: 0.3, accel_max_mps2: 2.0}
        tracker: {rate_hz: 30.0, latency_s: 0.03, position_noise_m: 3.0e-4,
                  angle_noise_rad: 5.0e-3, drop_rate: 0.0}
        pushes:                     # the red arrow of Fig. 4(b): sideways, ahead of the centre
          - {time_s: 4.0, point_m: [0.02, 0.0], direction: [0.0, 1.0], impulse_ns: 0.3}
        seed: 1
  success: {tracking_error_mean_m: 0.02, recovery_band_m: 0.02, recovery_max_s: 3.0}

conditions:
  - name: nlp_stc
    formulation: *stc
    solver: *ipopt_warm
  # added on 2026-12-23, before its first run: the paper's controller (IPOPT) re-solved at
  # 15 Hz, two camera periods. On this machine its 30 Hz step takes 21 ms at the median, 33 ms
  # at p90 and 39 ms at p99 (hw_line nlp_stc, the machine otherwise idle, at 7d37bea), and the
  # slow steps come in runs: the line stopped on 10 missed deadlines in a row. A shorter
  # per-step limit fails those steps instead (24% of steps over 0.8 of the period, in runs of
  # up to 10: more than the 5 failed solves in a row the stage stops on)
  - name: nlp_stc_15hz
    formulation: *stc
    solver: *ipopt_warm
    task: {stage: {period_s: 0.0666666667}}
  # added after the first runs, where IPOPT's p99 overran the 33 ms period (docs/results.md):
  # the speed scheme the issue asks for beside the paper's controller, the profile unchanged
  - name: nlp_stc_rti
    formulation: *stc
    solver: *sqp_rti
    initial_solver: *ipopt_warm
  # added on 2026-12-16 (e83e04a), before its first hardware run: the tracking variant, side by side
  - name: nlp_stc_track
    formulation: *stc_track
    solver: *sqp_rti
    initial_solver: *ipopt_warm

  # added on 2026-12-17 (07f3792), after the first rig runs showed the first variant
  # trailing the paper's controller on every trial: the variant's second form (anchor
  # stc_track_c), chosen offline on the MuJoCo proxy (one lap of hw_circle's circle on fig3's
  # MuJoCo plant with the rig's block; the model's c swept over 0.038-0.075 m before any rig run
  # of it): the deviation cost, Euler, the path's heading, and the model's limit-surface ratio c
  # = 0.05 m (the block's sliding test gives 0.075 m, with which the plans cut inside; the
  # default 0.038 m lags). Chosen on the circle; the line and the letters are held out.
  - name: nlp_stc_track_c
    formulation: *stc_track_c
    solver: *sqp_rti
    initial_solver: *ipopt_warm
    task: {slider: {c_m: 0.05}}

  # added on 2026-12-17 (fa6b138), before its first rig run: the classic real-time iteration, one SQP
  # iteration a control step (Diehl's scheme), beside the two of nlp_stc_rti. Offline, on one
  # lap of the circle on the controllers' model, HPIPM's two QPs are 0.76 of the 0.85 ms
  # CasADi call, and one iteration costs 1.03 ms a step against 1.38 at the same 7.5 mm error
  - name: nlp_stc_rti1
    formulation: *stc
    solver: *sqp_rti1
    initial_solver: *ipopt_warm

  # added on 2026-12-24, before its first rig run: the paper's controller (IPOPT) with the
  # horizon's reference carried on past the path's end (task.reference.after_end: continue)
  # instead of held there; the trial and its judgement end at the path's end as before.
  # Offline (hw_ipopt_steps.yaml, 2026-12-24) the held end's standing knots are what make the
  # line's steps slow: 10 iterations a step at the median, 4 with the reference carried on
  - name: nlp_stc_continue
    formulation: *stc
    solver: *ipopt_warm
    task: {reference: {after_end: continue}}

  # added on 2026-12-24, before its first rig run: the paper's controller as the paper ran it
  # (anchor snopt_paper), with the reference held at the path's end as nlp_stc
  - name: snopt_paper
    formulation: *stc
    solver: *snopt_paper

report:
  figures: [fig5.png]   # drawn from these rows by `make reproduce`
  # the figure's panels: the paper's controller (IPOPT) beside the project's tracking
  # variant in its second form, each shape once (declared 2026-12-24 with the figure)
  compare: [[nlp_stc, nlp_stc_track_c]]
  metrics: [tracking_error_mean_m, tracking_error_max_m, path_error_mean_m, compute_time_mean_s,
            compute_time_p99_s, control_rate_hz, deadline_misses, measurement_age_mean_s,
            estimation_error_mean_m, recovery_time_max_s]
