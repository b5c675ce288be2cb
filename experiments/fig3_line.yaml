# Fig. 3 (line): closed-loop tracking of a straight line, NLP-STC vs NLP-CC vs MIQP
# (paper section 4.2). 100 episodes from perturbed starts; every controller gets a feasible
# initial control trajectory (the MIQP its nominal). Parameters from the paper.
name: fig3_line
description: >
  Straight line of 0.5 m at 0.05 m/s, h = 0.3 s, N = 35, starts perturbed uniformly within
  +-[0.03 m, 0.03 m, 0.4 rad, 0.025 m]; exact motion-cone plant, command held for h.
seed: 20261213
trials: 100
time_limit_s: 600

anchors:
  ipopt: &ipopt {name: ipopt, tol: 1.0e-6, max_iter: 1000}
  # the declared NLP controller: IPOPT from the previous solution shifted by one step, primal
  # and dual (section 3.4), barrier started small; no iteration log (it costs ~15% per solve)
  ipopt_warm: &ipopt_warm
    name: ipopt
    tol: 1.0e-6
    max_iter: 1000
    options: {warm_start_init_point: "yes", mu_init: 1.0e-4, warm_start_bound_push: 1.0e-6,
              warm_start_mult_bound_push: 1.0e-6, print_level: 0}
  # real-time iterations (the speed scheme of the field, as in acados): a fixed 2 SQP iterations
  # per control step from the shifted last solution, Gauss-Newton Hessian (the cost's), QPs by
  # HPIPM (stage structure detected), JIT-compiled functions; the episode's first plan comes
  # from the IPOPT controller's solve (initial_solver below)
  sqp_rti: &sqp_rti
    name: sqp
    max_iter: 2
    real_time_iteration: true
    hessian: gauss_newton
    jit: true
    # HPIPM's residual tolerances 1e-6 (speed_abs: 1e-8): 9 QP iterations instead of 11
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
  hybrid: &hybrid {kind: qs_miqp, sections: [1, 5, 5, 5, 5, 5, 5, 4],
                   mode_weights: [0, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1],
                   big_m_force: 0.6, big_m_velocity: 0.2, condensed: true}

task:
  kind: qs_mpc
  slider: {side: 0.09, mass: 1.05, mu_ground: 0.35, mu_pusher: 0.3}
  limits: {fn_max: 1.0, dpy_max: 0.1, py_max: 0.045}
  weights:
    q: [30.0, 30.0, 1.0, 0.0]           # 10 diag(3, 3, 0.1, 0)
    q_n: [6000.0, 6000.0, 200.0, 0.0]   # 2000 diag(3, 3, 0.1, 0)
    r: [0.5, 0.5, 0.005]                # 0.5 diag(1, 1, 0.01)
  horizon: {n: 35, h: 0.3}              # prediction step (s)
  control_period_s: 0.3                 # the paper executes u0 and shifts by one step
  reference: {kind: line, length_m: 0.5, speed_mps: 0.05}
  perturbation: [0.03, 0.03, 0.4, 0.025]
  initial_control: feasible
  success: {final_error_m: 0.02, workspace_m: 0.2, max_off_face_s: 1.0, slip_threshold: 1.0e-3}
  plant: {kind: motion_cone, substep_s: 0.005}

conditions:
  # declared up front: nlp_stc is the paper's controller; nlp_stc_fatrop is the same NLP on
  # the structure-exploiting solver with JIT-compiled functions, nlp_stc_rti the same NLP by
  # real-time iterations (the two speed schemes, reported side by side); the MIQP runs on
  # Gurobi (pip licence, condensed form) and on DAQP (open, full form), one formulation
  - name: nlp_stc
    formulation: *stc
    solver: *ipopt_warm
  - name: nlp_stc_fatrop      # Fatrop stalls at tol 1e-6 (unscaled dual infeasibility ~1e-5)
    formulation: *stc
    solver: {name: fatrop, tol: 1.0e-4, max_iter: 200, jit: true,
             options: {mu_init: 1.0e-3, print_level: 0}}
  - name: nlp_stc_rti       # started from nlp_stc's converged first plan: from the nominal
    formulation: *stc       # guess the iterations settle on worse KKT points (docs/results.md)
    solver: *sqp_rti
    initial_solver: *ipopt_warm
  - name: nlp_cc
    formulation: {kind: qs_nlp, friction: {kind: cc, slack_weight: 1000}}
    solver: *ipopt_warm
  - name: miqp
    formulation: *hybrid
    solver: {name: gurobi, mip_gap: 1.0e-4}
  - name: miqp_daqp          # the full form (states kept): DAQP fails on the condensed one at h = 0.3
    formulation: {<<: *hybrid, condensed: false}
    solver: {name: daqp}

  - name: paper_nlp_stc_snopt   # the paper's controller as the paper ran it
    formulation: *stc
    solver: *snopt_paper

report:
  figures: [fig3.png]   # drawn from these rows by `make reproduce`
  baseline: nlp_cc
  metrics: [solve_time_median_s, solve_time_p90_s, solve_time_max_s, solve_fail_count, tracking_error_mean_m,
            tracking_error_max_m, final_error_m, mode_agreement]
  paper:
    nlp_stc: {nlp_solve_time_avg_s: 0.02}
  paper_note: >
    Fig. 3 gives distributions only; the text says the NLP solves within 0.02 s on average and
    outperforms the MIQP on the line in everything but the maximum error bound.
