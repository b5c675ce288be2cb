# Quasi-static planning (paper sections 2.3, 3.3, 3.4): push a square slider from rest at the
# origin to a random goal pose, given only the straight-line desired state trajectory and the
# trivial static initial guess. Every plan is executed on the exact motion-cone plant.
name: qs_planning
description: >
  Direct NLP (9) with friction as STC (8) in several forms and as relaxed CC (1),
  N = 35 knots, trivial static initial guess, judged by rollout on the exact plant.
seed: 20261212
trials: 100
time_limit_s: 20          # hard limit per trial (s), enforced by the executor

task:
  kind: qs_planning
  slider: {side: 0.09, mass: 1.05, mu_ground: 0.35, mu_pusher: 0.3}   # Hogan & Rodriguez
  limits: {fn_max: 1.0, dpy_max: 0.1, py_max: 0.045}                  # N, m/s, m (|py| <= a/2)
  weights:                                                            # paper section 4.2
    q: [30.0, 30.0, 1.0, 0.0]           # 10 diag(3, 3, 0.1, 0)
    q_n: [6000.0, 6000.0, 200.0, 0.0]   # 2000 diag(3, 3, 0.1, 0)
    r: [0.5, 0.5, 0.005]                # 0.5 diag(1, 1, 0.01)
  horizon: {n: 35, h: 0.1}              # knots, s
  goal:                                 # relative to the start pose at the origin
    x: {low: 0.10, high: 0.25}          # m
    y: {low: -0.05, high: 0.05}         # m
    theta: {low: -0.3, high: 0.3}       # rad
  success:
    position_tol_m: 0.01
    orientation_tol_rad: 0.1
    friction_tol: 1.0e-3                # N
    slip_threshold: 1.0e-3              # m/s: |dpy| above this counts as sliding
  plant_substep_s: 0.005

anchors:                  # a place for YAML anchors; ignored by the pipeline
  ipopt: &ipopt {name: ipopt, tol: 1.0e-6, max_iter: 1000}

conditions:
  - name: cc-ipopt
    formulation: {kind: qs_nlp, friction: {kind: cc, slack_weight: 1000}}
    solver: *ipopt
  - name: stc_literal-ipopt
    formulation: {kind: qs_nlp, friction: {kind: stc, form: literal}}
    solver: *ipopt
  - name: stc_literal_slack-ipopt
    formulation: {kind: qs_nlp, friction: {kind: stc, form: literal, slack_weight: 1000}}
    solver: *ipopt
  - name: stc_smooth-ipopt
    formulation: {kind: qs_nlp, friction: {kind: stc, form: smooth, eps: 0.01, slack_weight: 1000}}
    solver: *ipopt
  - name: stc_smooth_homotopy-ipopt      # widths 0.1, then 0.03, then 0.01 m/s, warm-started
    formulation: {kind: qs_nlp, friction: {kind: stc, form: smooth, eps: 0.01, slack_weight: 1000,
                                           homotopy: [0.1, 0.03]}}
    solver: *ipopt
  - name: stc_smooth_noslack-ipopt
    formulation: {kind: qs_nlp, friction: {kind: stc, form: smooth, eps: 0.01}}
    solver: *ipopt
  - name: stc_aux-ipopt
    formulation: {kind: qs_nlp, friction: {kind: stc, form: aux, slack_weight: 1000}}
    solver: *ipopt
  - name: stc_squared-ipopt
    formulation: {kind: qs_nlp, friction: {kind: stc, form: squared, eps: 0.1, slack_weight: 1000}}
    solver: *ipopt
  # sqpmethod with the cost's Hessian (Gauss-Newton: the constraints' curvature dropped, so the
  # QPs stay convex) and HPIPM, which detects the stage structure; the OSQP rows below keep
  # the issue's sqpmethod + OSQP with an eigen-clipped exact Hessian
  - name: stc_smooth-sqp_gn_hpipm
    formulation: {kind: qs_nlp, friction: {kind: stc, form: smooth, eps: 0.01, slack_weight: 1000}}
    solver: &sqp_gn_hpipm {name: sqp, tol: 1.0e-6, max_iter: 200, hessian: gauss_newton,
                           options: {qpsol: hpipm}}
  - name: cc-sqp_gn_hpipm
    formulation: {kind: qs_nlp, friction: {kind: cc, slack_weight: 1000}}
    solver: *sqp_gn_hpipm

  # Fatrop has no NLP scaling of its own: these rows give it IPOPT's gradient-based objective
  # scaling (the objective times min(1, 100 / max |grad f(w0)|)); the grid's rows have none
  - name: stc_smooth-fatrop_scaled
    formulation: {kind: qs_nlp, friction: {kind: stc, form: smooth, eps: 0.01, slack_weight: 1000}}
    solver: &fatrop_scaled {name: fatrop, tol: 1.0e-4, max_iter: 1000, objective_scaling: gradient}
  - name: cc-fatrop_scaled
    formulation: {kind: qs_nlp, friction: {kind: cc, slack_weight: 1000}}
    solver: *fatrop_scaled

grids:
  # The best STC form (declared here: the smooth same-sign trigger with a penalised slack) and
  # CC with every other NLP solver. Tolerances per solver: IPOPT's tol bounds its *scaled* NLP
  # error; Fatrop has no NLP scaling and stalled at an unscaled dual infeasibility of ~2e-5 on
  # sliding plans, so it gets 1e-4 (its optima then agreed with IPOPT's within 0.1% in a trial
  # of 8 goals); SQP (sqpmethod + OSQP) and SNOPT take tol as primal and dual tolerance.
  - name: "{formulation.friction.kind}_smooth-{solver.name}"
    base:
      formulation: {kind: qs_nlp, friction: {kind: stc, form: smooth, eps: 0.01, slack_weight: 1000}}
    axes:
      solver: [{name: fatrop, tol: 1.0e-4, max_iter: 1000},
               {name: sqp, tol: 1.0e-6, max_iter: 50},
               {name: snopt, tol: 1.0e-6, max_iter: 1000}]
  - name: "cc-{solver.name}"
    base:
      formulation: {kind: qs_nlp, friction: {kind: cc, slack_weight: 1000}}
    axes:
      solver: [{name: fatrop, tol: 1.0e-4, max_iter: 1000},
               {name: sqp, tol: 1.0e-6, max_iter: 50},
               {name: snopt, tol: 1.0e-6, max_iter: 1000}]

report:
  baseline: cc-ipopt
  time_shift_s: 0.01
  metrics: [final_position_error_m, final_orientation_error_rad, friction_violation_max_n,
            mode_agreement]
  paper:
    stc_smooth-snopt: {time_avg_s: 0.02}
  paper_note: >
    the paper gives no table for quasi-static planning; its one figure (section 4.2) is "the NLP
    can be solved within 0.02 s on average" for the warm-started MPC with SNOPT on an AMD Ryzen 7
    2700X, shown beside the closest condition here (cold, static initial guess).
