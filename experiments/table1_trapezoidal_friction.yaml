# Table 1's friction half with the gap-rate complementarity and the trapezoidal position update
# (formulation.position_update), declared with the activation half's
# (table1_trapezoidal_activation.yaml) on 2026-12-24 before either's first full run, so that
# both halves' comparisons are made under the same model; the hinge is frictionless, so the
# rule changes the steps in contact, not the coast. The same columns, goals and replays as
# table1_gap_rate_friction.yaml, so rows pair with its reference trial by trial.
extends: table1_gap_rate_friction.yaml
name: table1_trapezoidal_friction
description: >
  Table 1's friction half (the strict setup's IPOPT columns) with the gap-rate
  complementarity and the trapezoidal position update: every plan checked, its impulses
  checked and replayed in MuJoCo.
anchors:
  ipopt: &ipopt {name: ipopt, tol: 1.0e-6, max_iter: 3000, derivatives: compiled_stages, options: {mu_strategy: adaptive}}
  stc: &stc {kind: stc, form: smooth, eps: 0.01, slack_weight: 1.0e4}
  cc: &cc {kind: cc, slack_weight: 1.0e4}
conditions:
  - name: ipopt_stc_trapezoidal
    formulation: {kind: arm_cito, gap_rate: true, position_update: trapezoidal, friction: *stc}
    solver: *ipopt
  - name: ipopt_cc_trapezoidal
    formulation: {kind: arm_cito, gap_rate: true, position_update: trapezoidal, friction: *cc}
    solver: *ipopt
report:
  baseline: ipopt_cc_trapezoidal
  pairs: [[ipopt_stc_trapezoidal, ipopt_cc_trapezoidal]]
