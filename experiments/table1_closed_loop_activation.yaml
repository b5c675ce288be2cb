# Table 1's activation half with the gap-rate complementarity, executed closed loop in MuJoCo:
# the plan tracked by the PD replay and re-solved from the measured state at every knot over
# the knots that remain (pipeline.tasks.arm_closed_loop), until the release knot of the plan
# in force: once thrown the box slides out of the arm's reach (goals up to 1.0 m, reach about
# 0.6 m), so feedback can correct the push only until the release. The same goals and plans as
# table1_gap_rate_activation.yaml (its servoj and decomposition replays left out: they are in
# that reference), so rows pair with its reference trial by trial. Declared 2026-12-24 with the
# friction half's settings before the first full run, after a look at 3 goals of another seed
# (7) a column: closed loop reached none (open loop none), 2 of 6 ended closer.
# accept: solved (every re-plan the solver solves replaces the plan in force), as declared: the
# friction half's `accept: checked`, set there after its first full run, was not run on this
# half; both of this half's columns use the same rule.
extends: table1_gap_rate_activation.yaml
name: table1_closed_loop_activation
description: >
  Table 1's activation half (the strict setup's IPOPT columns, gap-rate complementarity), each
  plan executed in MuJoCo open loop and closed loop (a shrinking-horizon re-plan at every knot
  until the release).
task:
  replay:
    servoj: false
    causes: null
    closed_loop: {every_knots: 1, min_knots: 2, until_release: true, replan_time_limit_s: 10.0,
                 accept: solved}
report:
  layout: closed_loop
  metrics: [replay_success, replay_final_error, closed_loop_success, closed_loop_final_error,
            closed_loop_replans, closed_loop_replans_failed, closed_loop_replan_time_median_s,
            closed_loop_replans_in_budget]
