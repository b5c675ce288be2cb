# Fig. 5 (paper section 4.2, hardware): the circle, radius 0.15 m, 5 laps at 0.3 rad/s,
# without pushes (Fig. 5(a)) and with them (Fig. 5(b)). The stage, the controller and the rig as
# hw_line.yaml (extended); declared before the first run.
extends: hw_line.yaml
name: hw_circle
time_limit_s: 600         # a trial is 105 s of tracking at time_scale 1
description: >
  Circle of radius 0.15 m, 5 laps at 0.3 rad/s (0.045 m/s), the paper's controller re-solved
  every 1/30 s against the simulated rig; without and with external pushes.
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
  reference: {kind: circle, radius_m: 0.15, laps: 5, angular_velocity_radps: 0.3}
  stage:
    safety: {workspace_x_m: [-0.4, 0.4], workspace_y_m: [-0.2, 0.5]}
  rig:
    sim:
      profile:
        pushes: []
  success: {tracking_error_mean_m: 0.019}   # the paper's mean error on the circle

conditions:
  - name: nlp_stc
    formulation: *stc
    solver: *ipopt_warm
  - name: nlp_stc_rti                  # added after the first runs: see hw_line.yaml
    formulation: *stc
    solver: *sqp_rti
    initial_solver: *ipopt_warm
  - name: nlp_stc_pushed               # Fig. 5(b): a push outwards in laps 2 and 4
    formulation: *stc
    solver: *ipopt_warm
    task:
      rig:
        sim:
          profile:
            pushes: &pushes
              - {time_s: 30.0, point_m: [0.0, 0.0], direction: [1.0, 0.0], impulse_ns: 0.3}
              - {time_s: 75.0, point_m: [0.0, 0.0], direction: [-1.0, 0.0], impulse_ns: 0.3}
  # added on 2026-12-23, before its first run: the paper's controller (IPOPT) re-solved at
  # 15 Hz, two camera periods. On this machine its 30 Hz step takes 21 ms at the median, 33 ms
  # at p90 and 39 ms at p99 (hw_line.yaml's nlp_stc, the machine otherwise idle, at 7d37bea), and the
  # slow steps come in runs: the line stopped on 10 missed deadlines in a row. A shorter
  # per-step limit fails those steps instead (24% of steps over 0.8 of the period, in runs of
  # up to 10: more than the 5 failed solves in a row the stage stops on)
  - name: nlp_stc_15hz
    formulation: *stc
    solver: *ipopt_warm
    task: {stage: {period_s: 0.0666666667}}
  - name: nlp_stc_15hz_pushed
    formulation: *stc
    solver: *ipopt_warm
    task: {stage: {period_s: 0.0666666667}, rig: {sim: {profile: {pushes: *pushes}}}}
  - name: nlp_stc_rti_pushed
    formulation: *stc
    solver: *sqp_rti
    initial_solver: *ipopt_warm
    task: {rig: {sim: {profile: {pushes: *pushes}}}}
  # added on 2026-12-16 (e83e04a), before its first hardware run: the tracking variant on the reference
  # whose poses and push agree (heading sticking: the circle's central push, |ft| = 0.2 fn,
  # stays inside the friction cone)
  - name: nlp_stc_track
    formulation: *stc_track
    solver: *sqp_rti
    initial_solver: *ipopt_warm
    task: {reference: {heading: sticking}}
  - name: nlp_stc_track_pushed
    formulation: *stc_track
    solver: *sqp_rti
    initial_solver: *ipopt_warm
    task: {reference: {heading: sticking}, rig: {sim: {profile: {pushes: *pushes}}}}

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
  - name: nlp_stc_track_c_pushed
    formulation: *stc_track_c
    solver: *sqp_rti
    initial_solver: *ipopt_warm
    task: {slider: {c_m: 0.05}, rig: {sim: {profile: {pushes: *pushes}}}}

  # added on 2026-12-17 (fa6b138), before its first rig run: the classic real-time iteration, one SQP
  # iteration a control step (Diehl's scheme), beside the two of nlp_stc_rti (see hw_line.yaml)
  - name: nlp_stc_rti1
    formulation: *stc
    solver: *sqp_rti1
    initial_solver: *ipopt_warm
  - name: nlp_stc_rti1_pushed
    formulation: *stc
    solver: *sqp_rti1
    initial_solver: *ipopt_warm
    task: {rig: {sim: {profile: {pushes: *pushes}}}}

  # added on 2026-12-24, before its first rig run: the paper's controller (IPOPT) with the
  # horizon's reference carried on past the path's end (task.reference.after_end: continue)
  # instead of held there; the trial and its judgement end at the path's end as before.
  # Offline (hw_ipopt_steps.yaml, 2026-12-24) the held end's standing knots are what make the
  # line's steps slow, 10 iterations a step at the median against 4 with the reference carried
  # on; on the rig the circle's steps grow over its last 9 s only
  - name: nlp_stc_continue
    formulation: *stc
    solver: *ipopt_warm
    task: {reference: {after_end: continue}}
  - name: nlp_stc_continue_pushed
    formulation: *stc
    solver: *ipopt_warm
    task: {reference: {after_end: continue}, rig: {sim: {profile: {pushes: *pushes}}}}

  # added on 2026-12-24, before its first rig run: the paper's controller as the paper ran it
  # (anchor snopt_paper), with the reference held at the path's end as nlp_stc
  - name: snopt_paper
    formulation: *stc
    solver: *snopt_paper
  - name: snopt_paper_pushed
    formulation: *stc
    solver: *snopt_paper
    task: {rig: {sim: {profile: {pushes: *pushes}}}}

report:
  figures: [fig5.png]   # drawn from these rows by `make reproduce`
  # the figure's panels: the paper's controller (IPOPT) beside the project's tracking
  # variant in its second form, each shape once (declared 2026-12-24 with the figure)
  compare: [[nlp_stc, nlp_stc_track_c], [nlp_stc_pushed, nlp_stc_track_c_pushed]]
  paper:
    nlp_stc: {tracking_error_mean_m: 0.019, compute_time_mean_s: 0.0255}
