# Table 1's friction half in the paper's setup (table1_gap_rate_paper_friction.yaml: IPOPT as
# IFOPT sets it, the gap-rate complementarity), executed closed loop in MuJoCo with the strict
# setup's closed-loop recipe (table1_closed_loop_friction.yaml's *_on_face_no_slip_soft_landing
# columns: the tip starting on the face, no sliding contact, a soft landing, a re-plan at every
# knot checked after its first step). The same goals as the paper setup's gap-rate columns, so
# rows pair with that reference trial by trial. Declared 2026-12-24 before its first run, with
# no look on this setup, for the issue's "report each column three ways" on the paper's
# columns. SNOPT's columns are left out: at the paper's 1e-2 their plans fail the plan checks
# (0 and 1 of 100), which a checked closed loop applies to every re-plan. The translation half
# is left out: its box leaves the arm's reach at the release, and the strict setup's closed
# loop reached 0 and 2 goals there.
extends: table1_gap_rate_paper_friction.yaml
name: table1_closed_loop_paper_friction
description: >
  Table 1's friction half (the paper's IPOPT settings, gap-rate complementarity), each plan
  executed in MuJoCo open loop and closed loop (a shrinking-horizon re-plan at every knot), with
  the strict setup's closed-loop recipe.
task:
  replay:
    servoj: false
    causes: null
    closed_loop: {every_knots: 1, min_knots: 2, until_release: false, replan_time_limit_s: 10.0,
                  accept: checked_after_first_step}
  scene: {arm: {start: {tip_xyz_m: [0.4399, 0.0, 0.05]}}}
anchors:
  ipopt_paper: &ipopt_paper
    {name: ipopt, tol: 1.0e-3, max_iter: 3000, derivatives: compiled_stages,
     options: {hessian_approximation: limited-memory, constr_viol_tol: 1.0e-4,
               linear_solver: mumps, jacobian_approximation: exact}}
  stc: &stc {kind: stc, form: smooth, eps: 0.01, slack_weight: 1.0e4}
  cc: &cc {kind: cc, slack_weight: 1.0e4}
  recipe: &recipe {kind: arm_cito, gap_rate: true, no_slip_gap_m: 0.003, landing_speed_mps: 0.02}
conditions:
  - name: paper_ipopt_stc_gap_rate_on_face_no_slip_soft_landing
    formulation: {<<: *recipe, friction: *stc}
    solver: *ipopt_paper
  - name: paper_ipopt_cc_gap_rate_on_face_no_slip_soft_landing
    formulation: {<<: *recipe, friction: *cc}
    solver: *ipopt_paper
report:
  layout: closed_loop
  baseline: paper_ipopt_cc_gap_rate_on_face_no_slip_soft_landing
  pairs: [[paper_ipopt_stc_gap_rate_on_face_no_slip_soft_landing,
           paper_ipopt_cc_gap_rate_on_face_no_slip_soft_landing]]
  metrics: [replay_success, replay_final_error, closed_loop_success, closed_loop_final_error,
            closed_loop_replans, closed_loop_replans_failed, closed_loop_replan_time_median_s,
            closed_loop_replans_in_budget]
