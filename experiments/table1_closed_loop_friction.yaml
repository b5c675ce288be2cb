# Table 1's friction half with the gap-rate complementarity, executed closed loop in MuJoCo:
# the plan tracked by the PD replay and re-solved from the measured state at every knot over
# the knots that remain (pipeline.tasks.arm_closed_loop). The same goals and plans as
# table1_gap_rate_friction.yaml (its servoj and decomposition replays left out: they are in
# that reference), so rows pair with its reference trial by trial. Declared 2026-12-24 before
# the first full run, after a look at 4 goals of another seed (7) on the STC column:
# re-planning every 5 knots reached 2 of 4 goals, every knot 3 of 4 (open loop 1 of 4); a
# re-plan over the last knot alone was solved in none of the 4 trials, so none is made
# (min_knots 2). The box stays on its hinge within reach, so re-plans go on to the end.
# accept: checked (a re-plan replaces the plan in force only if its plan passes the task's plan
# checks) set 2026-12-24 after the first full run of both halves at 8d32fd7, which took every
# re-plan the solver solved: CC friction's re-plans, solved with slack, spun the box by up to
# 13.7 rad (38 of 100 goals more than 0.5 rad off; STC's none); a controller should not
# execute a plan its own checks reject. Both columns rerun (the plan checks' penetration then
# read knots 1..N only: a re-plan's start is measured, and MuJoCo's soft contact leaves the tip
# a little inside the box there; the first rerun rejected 49% of STC's re-plans for it).
extends: table1_gap_rate_friction.yaml
name: table1_closed_loop_friction
description: >
  Table 1's friction half (the strict setup's IPOPT columns, gap-rate complementarity), each
  plan executed in MuJoCo open loop and closed loop (a shrinking-horizon re-plan at every knot).
task:
  replay:
    servoj: false
    causes: null
    closed_loop: {every_knots: 1, min_knots: 2, until_release: false, replan_time_limit_s: 10.0,
                 accept: checked}
report:
  layout: closed_loop
  metrics: [replay_success, replay_final_error, closed_loop_success, closed_loop_final_error,
            closed_loop_replans, closed_loop_replans_failed, closed_loop_replan_time_median_s,
            closed_loop_replans_in_budget]
