# Table 1's activation half with the gap-rate complementarity and the trapezoidal position
# update (formulation.position_update): the gap-rate plans' slide, released at the plan's
# state, ends 2.1 cm from the goal on average, backward Euler's h v0 / 2 short of Coulomb's
# distance (table1_gap_rate_activation's reference). The same columns, goals and replays as
# table1_gap_rate_activation.yaml, so rows pair with its reference trial by trial. Declared
# 2026-12-24 before the first full run, after a look at 4 goals of another seed (7) without
# CA: the released slide ended 1.1-1.4 mm from the goal (backward Euler 13-33 mm), 3 of 4
# plans passed the checks (as with backward Euler), all 3 impulse-consistent once the gap
# rate also forbade force on a point leaving the tip at the step's end (without that row the
# rule let the box leave at twice the tip's mean speed); no MuJoCo replay reached the goal.
extends: table1_gap_rate_activation.yaml
name: table1_trapezoidal_activation
description: >
  Table 1's activation half (the strict setup's IPOPT columns) with the gap-rate
  complementarity and the trapezoidal position update: every plan checked, its impulses
  checked and replayed in MuJoCo.
anchors:
  ipopt: &ipopt {name: ipopt, tol: 1.0e-6, max_iter: 3000, derivatives: compiled_stages, options: {mu_strategy: adaptive}}
  stc: &stc {kind: stc, form: smooth, eps: 0.01, slack_weight: 1.0e4}
  ca: &ca {task: state, form: smooth, eps: 0.01}
conditions:
  - name: ipopt_with_ca_trapezoidal
    formulation: {kind: arm_cito, gap_rate: true, position_update: trapezoidal, friction: *stc,
                  activation: *ca}
    solver: *ipopt
  - name: ipopt_without_ca_trapezoidal
    formulation: {kind: arm_cito, gap_rate: true, position_update: trapezoidal, friction: *stc}
    solver: *ipopt
report:
  baseline: ipopt_without_ca_trapezoidal
  pairs: [[ipopt_with_ca_trapezoidal, ipopt_without_ca_trapezoidal]]
