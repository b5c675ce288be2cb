# Table 1's friction half with the gap-rate complementarity in the paper's setup (`make
# table1`'s: IPOPT and SNOPT as IFOPT sets them, table1_friction.yaml's paper_* columns): the
# same goals, formulations, replays and limits as table1_gap_rate_friction.yaml, 100 goals a
# column, so rows pair with table1_friction's paper_* rows trial by trial. Declared 2026-12-24
# (before the first run) for the issue's "the paper's eight columns under the variant, in the
# setup that make table1 uses"; the activation half's paper setup writes activation (5) as
# the paper does, which pushes from a distance (table1_gap_rate_activation.yaml).
extends: table1_gap_rate_friction.yaml
name: table1_gap_rate_paper_friction
description: >
  Table 1's friction half (the paper's setup, IPOPT and SNOPT) with the gap-rate
  complementarity: every plan checked, its impulses checked and replayed in MuJoCo.
anchors:
  ipopt_paper: &ipopt_paper
    {name: ipopt, tol: 1.0e-3, max_iter: 3000, derivatives: compiled_stages,
     options: {hessian_approximation: limited-memory, constr_viol_tol: 1.0e-4,
               linear_solver: mumps, jacobian_approximation: exact}}
  snopt_paper: &snopt_paper
    {name: snopt, tol: 1.0e-3, max_iter: 1000, derivatives: compiled_stages,
     options: {Major optimality tolerance: 1.0e-2, Minor feasibility tolerance: 1.0e-3,
               Iterations limit: 200000, Derivative option: 1, Verify level: 3}}
  stc: &stc {kind: stc, form: smooth, eps: 0.01, slack_weight: 1.0e4}
  cc: &cc {kind: cc, slack_weight: 1.0e4}
conditions:
  - name: paper_ipopt_stc_gap_rate
    formulation: {kind: arm_cito, gap_rate: true, friction: *stc}
    solver: *ipopt_paper
  - name: paper_ipopt_cc_gap_rate
    formulation: {kind: arm_cito, gap_rate: true, friction: *cc}
    solver: *ipopt_paper
  - name: paper_snopt_stc_gap_rate
    formulation: {kind: arm_cito, gap_rate: true, friction: *stc}
    solver: *snopt_paper
  - name: paper_snopt_cc_gap_rate
    formulation: {kind: arm_cito, gap_rate: true, friction: *cc}
    solver: *snopt_paper
report:
  baseline: paper_ipopt_cc_gap_rate
  pairs: [[paper_ipopt_stc_gap_rate, paper_ipopt_cc_gap_rate],
          [paper_snopt_stc_gap_rate, paper_snopt_cc_gap_rate]]
