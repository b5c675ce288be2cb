# Table 1's friction half with the gap-rate complementarity (formulation.gap_rate): a force
# acts only over a step whose gap stays closed, the loophole the failure decomposition
# (`make table1-execution`) measured in 87-90 of 100 plans. The strict setup's IPOPT columns,
# both sides, the same goals as table1_friction.yaml, so rows pair with its reference trial by
# trial. Declared 2026-12-24 (5f60a73) with the activation half's, before either's first full
# run (the look at 4 goals was on the activation half only).
extends: table1_friction.yaml
name: table1_gap_rate_friction
description: >
  Table 1's friction half (the strict setup's IPOPT columns) with the gap-rate
  complementarity: every plan checked, its impulses checked and replayed in MuJoCo.
anchors:
  ipopt: &ipopt {name: ipopt, tol: 1.0e-6, max_iter: 3000, derivatives: compiled_stages, options: {mu_strategy: adaptive}}
  stc: &stc {kind: stc, form: smooth, eps: 0.01, slack_weight: 1.0e4}
  cc: &cc {kind: cc, slack_weight: 1.0e4}
task:
  replay:
    plant: {servoj: {period_s: 0.002, lookahead_time_s: 0.1, gain: 300.0}}
    servoj: true
    # the decomposition's MuJoCo modes (the fine steps left out: with the arm held on its
    # path they end wherever the box lags the plan's, see docs/results.md)
    causes: {modes: [kinematic_arm, plan_forces, released]}
conditions:
  - name: ipopt_stc_gap_rate
    formulation: {kind: arm_cito, gap_rate: true, friction: *stc}
    solver: *ipopt
  - name: ipopt_cc_gap_rate
    formulation: {kind: arm_cito, gap_rate: true, friction: *cc}
    solver: *ipopt
report:
  baseline: ipopt_cc_gap_rate
  setups: null
  pairs: [[ipopt_stc_gap_rate, ipopt_cc_gap_rate]]
  metrics: [replay_success, replay_final_error, replay_servoj_success, replay_servoj_final_error,
            cause_kinematic_arm_success, cause_plan_forces_success, cause_plan_forces_final_error,
            cause_released_success, impulse_consistent]
