# Table 1's activation half with the gap-rate complementarity in the paper's settings (`make
# table1`'s IPOPT and SNOPT as IFOPT sets them): the same goals, formulations, replays and
# limits as table1_gap_rate_activation.yaml, 100 goals a column. With CA the activation is
# today's form (table1_contact_activation.yaml's paper_settings_* columns), not (5) as
# written, which pushes from a distance that no contact model executes; without CA the
# columns are the paper setup's own (paper_*_without_ca). Declared 2026-12-24, before the
# first run, beside table1_gap_rate_paper_friction.yaml.
extends: table1_gap_rate_activation.yaml
name: table1_gap_rate_paper_activation
description: >
  Table 1's activation half (the paper's IPOPT and SNOPT settings, today's activation form)
  with the gap-rate complementarity: every plan checked, its impulses checked and replayed in
  MuJoCo.
anchors:
  ipopt_paper: &ipopt_paper
    {name: ipopt, tol: 1.0e-3, max_iter: 3000, derivatives: compiled_stages,
     options: {hessian_approximation: limited-memory, constr_viol_tol: 1.0e-4,
               linear_solver: mumps, jacobian_approximation: exact}}
  snopt_paper: &snopt_paper
    {name: snopt, tol: 1.0e-3, max_iter: 1000, derivatives: compiled_stages,
     constraint_block_columns: 64,
     options: {Major optimality tolerance: 1.0e-2, Minor feasibility tolerance: 1.0e-3,
               Iterations limit: 200000, Derivative option: 1, Verify level: 3}}
  stc: &stc {kind: stc, form: smooth, eps: 0.01, slack_weight: 1.0e4}
  ca: &ca {task: state, form: smooth, eps: 0.01}
conditions:
  - name: paper_settings_ipopt_with_ca_gap_rate
    formulation: {kind: arm_cito, gap_rate: true, friction: *stc, activation: *ca}
    solver: *ipopt_paper
  - name: paper_ipopt_without_ca_gap_rate
    formulation: {kind: arm_cito, gap_rate: true, friction: *stc}
    solver: *ipopt_paper
  - name: paper_settings_snopt_with_ca_gap_rate
    formulation: {kind: arm_cito, gap_rate: true, friction: *stc, activation: *ca}
    solver: *snopt_paper
  - name: paper_snopt_without_ca_gap_rate
    formulation: {kind: arm_cito, gap_rate: true, friction: *stc}
    solver: *snopt_paper
report:
  baseline: paper_ipopt_without_ca_gap_rate
  pairs: [[paper_settings_ipopt_with_ca_gap_rate, paper_ipopt_without_ca_gap_rate],
          [paper_settings_snopt_with_ca_gap_rate, paper_snopt_without_ca_gap_rate]]
