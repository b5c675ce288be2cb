# Table 1's friction half with the gap-rate complementarity, the strict setup's SNOPT columns
# (table1_gap_rate_friction.yaml has its IPOPT columns): the same goals, formulations,
# replays and limits, 100 goals a column. Declared 2026-12-24 before the first run.
extends: table1_gap_rate_friction.yaml
name: table1_gap_rate_snopt_friction
description: >
  Table 1's friction half (the strict setup's SNOPT columns) with the gap-rate
  complementarity: every plan checked, its impulses checked and replayed in MuJoCo.
anchors:
  snopt: &snopt {name: snopt, tol: 1.0e-6, max_iter: 3000, derivatives: compiled_stages}
  stc: &stc {kind: stc, form: smooth, eps: 0.01, slack_weight: 1.0e4}
  cc: &cc {kind: cc, slack_weight: 1.0e4}
conditions:
  - name: snopt_stc_gap_rate
    formulation: {kind: arm_cito, gap_rate: true, friction: *stc}
    solver: *snopt
  - name: snopt_cc_gap_rate
    formulation: {kind: arm_cito, gap_rate: true, friction: *cc}
    solver: *snopt
report:
  baseline: snopt_cc_gap_rate
  pairs: [[snopt_stc_gap_rate, snopt_cc_gap_rate]]
