# Table 1's activation half with the gap-rate complementarity (formulation.gap_rate): a force
# acts only over a step whose gap stays closed, the loophole the failure decomposition
# (`make table1-execution`) measured in 98 of 100 plans. The strict setup's IPOPT columns, both
# sides, the same goals as table1_contact_activation.yaml, so rows pair with its reference trial
# by trial; the strict setup because activation as written pushes from a distance, which no
# contact model can execute. Declared 2026-12-24 (5f60a73) before the first full run, after a
# look at 4 goals of another seed (7): 3 of 4 plans passed the checks and were impulse-
# consistent (1 of 4 without), the MuJoCo replay ended closer on 3 of 4.
extends: table1_contact_activation.yaml
name: table1_gap_rate_activation
description: >
  Table 1's activation half (the strict setup's IPOPT columns) with the gap-rate
  complementarity: every plan checked, its impulses checked and replayed in MuJoCo.
anchors:
  ipopt: &ipopt {name: ipopt, tol: 1.0e-6, max_iter: 3000, derivatives: compiled_stages, options: {mu_strategy: adaptive}}
  stc: &stc {kind: stc, form: smooth, eps: 0.01, slack_weight: 1.0e4}
  ca: &ca {task: state, form: smooth, eps: 0.01}
task:
  replay:
    plant: {servoj: {period_s: 0.002, lookahead_time_s: 0.1, gain: 300.0}}
    servoj: true
    # the decomposition's MuJoCo modes (the fine steps left out: with the arm held on its
    # path they end wherever the box lags the plan's, see docs/results.md)
    causes: {modes: [kinematic_arm, plan_forces, released]}
conditions:
  - name: ipopt_with_ca_gap_rate
    formulation: {kind: arm_cito, gap_rate: true, friction: *stc, activation: *ca}
    solver: *ipopt
  - name: ipopt_without_ca_gap_rate
    formulation: {kind: arm_cito, gap_rate: true, friction: *stc}
    solver: *ipopt
report:
  baseline: ipopt_without_ca_gap_rate
  setups: null
  pairs: [[ipopt_with_ca_gap_rate, ipopt_without_ca_gap_rate]]
  metrics: [replay_success, replay_final_error, replay_servoj_success, replay_servoj_final_error,
            cause_kinematic_arm_success, cause_plan_forces_success, cause_plan_forces_final_error,
            cause_released_success, impulse_consistent]
