# Table 1's activation half with the gap-rate complementarity, the strict setup's SNOPT columns
# (table1_gap_rate_activation.yaml has its IPOPT columns): the same goals, formulations,
# replays and limits. 20 goals a column, not 100: the strict SNOPT activation columns average
# 26.8 s over their successful runs and 30% of their trial time ran to the 120 s limit
# (docs/results.md, "What bounds Table 1's speed targets"), about 2 h a column here. Declared
# 2026-12-24 before the first run.
extends: table1_gap_rate_activation.yaml
name: table1_gap_rate_snopt_activation
trials: 20
description: >
  Table 1's activation half (the strict setup's SNOPT columns, 20 goals) with the gap-rate
  complementarity: every plan checked, its impulses checked and replayed in MuJoCo.
anchors:
  snopt: &snopt {name: snopt, tol: 1.0e-6, max_iter: 3000, derivatives: compiled_stages, constraint_block_columns: 64}
  stc: &stc {kind: stc, form: smooth, eps: 0.01, slack_weight: 1.0e4}
  ca: &ca {task: state, form: smooth, eps: 0.01}
conditions:
  - name: snopt_with_ca_gap_rate
    formulation: {kind: arm_cito, gap_rate: true, friction: *stc, activation: *ca}
    solver: *snopt
  - name: snopt_without_ca_gap_rate
    formulation: {kind: arm_cito, gap_rate: true, friction: *stc}
    solver: *snopt
report:
  baseline: snopt_without_ca_gap_rate
  pairs: [[snopt_with_ca_gap_rate, snopt_without_ca_gap_rate]]
