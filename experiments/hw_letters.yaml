# Fig. 6 (paper section 4.2, hardware): the letters "n", "e" and "u", each a path read from a
# data file in experiments/paths/ (columns x_m, y_m; a user adds a shape by adding a file),
# followed at 0.04 m/s. The stage, the controller and the rig as hw_line.yaml (extended), no
# pushes; declared before the first run. Letters 0.15 m wide (n and u 0.2 m tall), strokes
# joined tangentially (the pushed block turns, it does not reverse).
extends: hw_line.yaml
name: hw_letters
description: >
  The letters n, e and u at 0.04 m/s, the paper's controller re-solved every 1/30 s against the
  simulated rig.
time_limit_s: 600

anchors:                            # as in hw_line.yaml
  ipopt_warm: &ipopt_warm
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
  reference: {kind: path, file: paths/letter_n.csv, speed_mps: 0.04}
  stage:
    safety: {workspace_x_m: [-0.3, 0.5], workspace_y_m: [-0.4, 0.4]}
  rig:
    sim:
      profile:
        pushes: []

conditions:
  - name: nlp_stc_n
    formulation: *stc
    solver: *ipopt_warm
    task: {success: {tracking_error_mean_m: 0.0313}}    # the paper's mean error on "n"
  - name: nlp_stc_e
    formulation: *stc
    solver: *ipopt_warm
    task: {reference: {kind: path, file: paths/letter_e.csv, speed_mps: 0.04},
           success: {tracking_error_mean_m: 0.0332}}
  - name: nlp_stc_u
    formulation: *stc
    solver: *ipopt_warm
    task: {reference: {kind: path, file: paths/letter_u.csv, speed_mps: 0.04},
           success: {tracking_error_mean_m: 0.0310}}

  # added on 2026-12-23, before its first run: the paper's controller (IPOPT) re-solved at
  # 15 Hz, two camera periods. On this machine its 30 Hz step takes 21 ms at the median, 33 ms
  # at p90 and 39 ms at p99 (hw_line.yaml's nlp_stc, the machine otherwise idle, at 7d37bea), and the
  # slow steps come in runs: the line stopped on 10 missed deadlines in a row. A shorter
  # per-step limit fails those steps instead (24% of steps over 0.8 of the period, in runs of
  # up to 10: more than the 5 failed solves in a row the stage stops on)
  - name: nlp_stc_15hz_n
    formulation: *stc
    solver: *ipopt_warm
    task: {stage: {period_s: 0.0666666667}, success: {tracking_error_mean_m: 0.0313}}
  - name: nlp_stc_15hz_e
    formulation: *stc
    solver: *ipopt_warm
    task: {stage: {period_s: 0.0666666667},
           reference: {kind: path, file: paths/letter_e.csv, speed_mps: 0.04},
           success: {tracking_error_mean_m: 0.0332}}
  - name: nlp_stc_15hz_u
    formulation: *stc
    solver: *ipopt_warm
    task: {stage: {period_s: 0.0666666667},
           reference: {kind: path, file: paths/letter_u.csv, speed_mps: 0.04},
           success: {tracking_error_mean_m: 0.0310}}

  # added after the first runs: see hw_line.yaml
  - name: nlp_stc_rti_n
    formulation: *stc
    solver: *sqp_rti
    initial_solver: *ipopt_warm
    task: {success: {tracking_error_mean_m: 0.0313}}
  - name: nlp_stc_rti_e
    formulation: *stc
    solver: *sqp_rti
    initial_solver: *ipopt_warm
    task: {reference: {kind: path, file: paths/letter_e.csv, speed_mps: 0.04},
           success: {tracking_error_mean_m: 0.0332}}
  - name: nlp_stc_rti_u
    formulation: *stc
    solver: *sqp_rti
    initial_solver: *ipopt_warm
    task: {reference: {kind: path, file: paths/letter_u.csv, speed_mps: 0.04},
           success: {tracking_error_mean_m: 0.0310}}

  # added on 2026-12-16 (e83e04a), before its first hardware run: the tracking variant, with the paper's
  # heading along the path (heading sticking is refused here: the letters' turns of radius
  # under 0.1 m need a central push outside the friction cone, |ft| > 0.3 fn)
  - name: nlp_stc_track_n
    formulation: *stc_track
    solver: *sqp_rti
    initial_solver: *ipopt_warm
    task: {success: {tracking_error_mean_m: 0.0313}}
  - name: nlp_stc_track_e
    formulation: *stc_track
    solver: *sqp_rti
    initial_solver: *ipopt_warm
    task: {reference: {kind: path, file: paths/letter_e.csv, speed_mps: 0.04},
           success: {tracking_error_mean_m: 0.0332}}
  - name: nlp_stc_track_u
    formulation: *stc_track
    solver: *sqp_rti
    initial_solver: *ipopt_warm
    task: {reference: {kind: path, file: paths/letter_u.csv, speed_mps: 0.04},
           success: {tracking_error_mean_m: 0.0310}}

  # added on 2026-12-17 (07f3792), after the first rig runs showed the first variant
  # trailing the paper's controller on every trial: the variant's second form (anchor
  # stc_track_c), chosen offline on the MuJoCo proxy (one lap of hw_circle's circle on fig3's
  # MuJoCo plant with the rig's block; the model's c swept over 0.038-0.075 m before any rig run
  # of it): the deviation cost, Euler, the path's heading, and the model's limit-surface ratio c
  # = 0.05 m (the block's sliding test gives 0.075 m, with which the plans cut inside; the
  # default 0.038 m lags). Chosen on the circle; the line and the letters are held out.
  - name: nlp_stc_track_c_n
    formulation: *stc_track_c
    solver: *sqp_rti
    initial_solver: *ipopt_warm
    task: {slider: {c_m: 0.05}, success: {tracking_error_mean_m: 0.0313}}
  - name: nlp_stc_track_c_e
    formulation: *stc_track_c
    solver: *sqp_rti
    initial_solver: *ipopt_warm
    task: {slider: {c_m: 0.05}, reference: {kind: path, file: paths/letter_e.csv, speed_mps: 0.04},
           success: {tracking_error_mean_m: 0.0332}}
  - name: nlp_stc_track_c_u
    formulation: *stc_track_c
    solver: *sqp_rti
    initial_solver: *ipopt_warm
    task: {slider: {c_m: 0.05}, reference: {kind: path, file: paths/letter_u.csv, speed_mps: 0.04},
           success: {tracking_error_mean_m: 0.0310}}

  # added on 2026-12-17 (fa6b138), before its first rig run: the classic real-time iteration, one SQP
  # iteration a control step (Diehl's scheme), beside the two of nlp_stc_rti (see hw_line.yaml)
  - name: nlp_stc_rti1_n
    formulation: *stc
    solver: *sqp_rti1
    initial_solver: *ipopt_warm
    task: {success: {tracking_error_mean_m: 0.0313}}
  - name: nlp_stc_rti1_e
    formulation: *stc
    solver: *sqp_rti1
    initial_solver: *ipopt_warm
    task: {reference: {kind: path, file: paths/letter_e.csv, speed_mps: 0.04},
           success: {tracking_error_mean_m: 0.0332}}
  - name: nlp_stc_rti1_u
    formulation: *stc
    solver: *sqp_rti1
    initial_solver: *ipopt_warm
    task: {reference: {kind: path, file: paths/letter_u.csv, speed_mps: 0.04},
           success: {tracking_error_mean_m: 0.0310}}

  # added on 2026-12-24, before its first rig run: the paper's controller (IPOPT) with the
  # horizon's reference carried on past the path's end (task.reference.after_end: continue)
  # instead of held there; the trial and its judgement end at the path's end as before.
  # Offline (hw_ipopt_steps.yaml, 2026-12-24) the held end's standing knots are what make the
  # line's steps slow: 10 iterations a step at the median, 4 with the reference carried on;
  # on the letters, which turn all the way, 19-27 held and 13-17 carried on
  - name: nlp_stc_continue_n
    formulation: *stc
    solver: *ipopt_warm
    task: {reference: {after_end: continue}, success: {tracking_error_mean_m: 0.0313}}
  - name: nlp_stc_continue_e
    formulation: *stc
    solver: *ipopt_warm
    task: {reference: {kind: path, file: paths/letter_e.csv, speed_mps: 0.04, after_end: continue},
           success: {tracking_error_mean_m: 0.0332}}
  - name: nlp_stc_continue_u
    formulation: *stc
    solver: *ipopt_warm
    task: {reference: {kind: path, file: paths/letter_u.csv, speed_mps: 0.04, after_end: continue},
           success: {tracking_error_mean_m: 0.0310}}

  # added on 2026-12-24, before its first rig run: the paper's controller as the paper ran it
  # (anchor snopt_paper), with the reference held at the path's end as nlp_stc
  - name: snopt_paper_n
    formulation: *stc
    solver: *snopt_paper
    task: {success: {tracking_error_mean_m: 0.0313}}
  - name: snopt_paper_e
    formulation: *stc
    solver: *snopt_paper
    task: {reference: {kind: path, file: paths/letter_e.csv, speed_mps: 0.04},
           success: {tracking_error_mean_m: 0.0332}}
  - name: snopt_paper_u
    formulation: *stc
    solver: *snopt_paper
    task: {reference: {kind: path, file: paths/letter_u.csv, speed_mps: 0.04},
           success: {tracking_error_mean_m: 0.0310}}

report:
  figures: [fig6.png]   # drawn from these rows by `make reproduce`
  # the figure's panels: the paper's controller (IPOPT) beside the project's tracking
  # variant in its second form, each shape once (declared 2026-12-24 with the figure)
  compare: [[nlp_stc_n, nlp_stc_track_c_n], [nlp_stc_e, nlp_stc_track_c_e], [nlp_stc_u, nlp_stc_track_c_u]]
  paper:
    nlp_stc_n: {tracking_error_mean_m: 0.0313, compute_time_mean_s: 0.017}
    nlp_stc_e: {tracking_error_mean_m: 0.0332, compute_time_mean_s: 0.017}
    nlp_stc_u: {tracking_error_mean_m: 0.0310, compute_time_mean_s: 0.017}
