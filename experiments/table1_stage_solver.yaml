# Table 1's friction task (the hinged box, one pair) on a stage-structured solver: Fatrop, whose
# Riccati recursion needs each constraint row to depend on one stage's state and inputs and
# each next state to be closed by a gap row x_{k+1} = F(x_k, u_k). The arm's NLP (2) as
# written ties knot k+1's states together implicitly (backward Euler: q_{k+1} - q_k - h
# v_{k+1} = 0, the dynamics at knot k+1); its explicit form (formulation.gaps: explicit) makes
# the next velocities a stage input v_next, x_{k+1} = (q_k + h v_next, v_next) the gap and the
# dynamics path rows of (x_k, v_next, tau, forces): the same equations, 8 variables a stage
# more. Fatrop gets the same compiled stage derivatives as IPOPT (solvers.compiled_stages,
# handed over as its function cache) and IPOPT's gradient-based objective scaling, as it has no
# NLP scaling of its own. Declared before its first full run (2026-12-17, ba1fc1f, after a look at 4
# goals, where no Fatrop solve converged in 3000 iterations with or without a convexified
# Hessian, and IPOPT took fewer iterations on the explicit form): IPOPT on both forms, Fatrop
# plain and with the Lagrangian's Hessian blocks eigenvalue-clipped; everything else as
# table1_friction.yaml's ipopt_stc (tolerance, iteration limit, time limit, goals).
extends: table1_friction.yaml
name: table1_stage_solver
description: >
  Table 1's friction task (STC friction, IPOPT's adaptive barrier) on the NLP's implicit and
  explicit (stage-structured) forms, IPOPT against Fatrop; 20 goals.
trials: 20

anchors:
  stc: &stc {kind: stc, form: smooth, eps: 0.01, slack_weight: 1.0e4}
  ipopt: &ipopt {name: ipopt, tol: 1.0e-6, max_iter: 3000, derivatives: compiled_stages, options: {mu_strategy: adaptive}}
  fatrop: &fatrop {name: fatrop, tol: 1.0e-6, max_iter: 3000, derivatives: compiled_stages,
                   objective_scaling: gradient}

task: {replay: null}                # the plans, not their replay, are compared here

conditions:
  - name: ipopt_implicit            # table1_friction.yaml's ipopt_stc
    formulation: {kind: arm_cito, friction: *stc}
    solver: *ipopt
  - name: ipopt_explicit
    formulation: {kind: arm_cito, gaps: explicit, friction: *stc}
    solver: *ipopt
  - name: fatrop_explicit
    formulation: {kind: arm_cito, gaps: explicit, friction: *stc}
    solver: *fatrop
  - name: fatrop_explicit_clipped
    formulation: {kind: arm_cito, gaps: explicit, friction: *stc}
    solver: {<<: *fatrop, options: {convexify_strategy: eigen-clip, convexify_margin: 1.0e-6}}

report:
  baseline: ipopt_implicit
  layout: null
  pairs: [[ipopt_explicit, ipopt_implicit], [fatrop_explicit, ipopt_explicit]]
  time_shift_s: 0.1
  metrics: [box_final_error_rad, normal_force_max_n]
  paper: null
