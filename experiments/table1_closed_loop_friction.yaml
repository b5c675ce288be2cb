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
anchors:
  ipopt: &ipopt {name: ipopt, tol: 1.0e-6, max_iter: 3000, derivatives: compiled_stages, options: {mu_strategy: adaptive}}
  stc: &stc {kind: stc, form: smooth, eps: 0.01, slack_weight: 1.0e4}
  cc: &cc {kind: cc, slack_weight: 1.0e4}
  # added on 2026-12-24 (after the full runs at 8d32fd7 and before the first run of these
  # columns): the plan checks applied to a re-plan from its second knot on. A look at 10 goals
  # of the STC column (closed_loop_rejections, and where each rejected re-plan keeps its slack)
  # found every rejected re-plan failing on slack and phi * fn at its first step alone (1e-4 to
  # 6e-3 there against at most 1e-5 on the later steps, the gap at its first knot 0.1-8 mm):
  # the step that leaves the measured state, which the re-plan cannot change. Both columns
  # declared together, on the same goals
  after_first: &after_first
    closed_loop: {every_knots: 1, min_knots: 2, until_release: false, replan_time_limit_s: 10.0,
                  accept: checked_after_first_step}
  # added on 2026-12-24 (at the commit that adds `hover_gap_m`, before the first run of these
  # columns): no hovering, the tip on the face or at least 3 mm off it (phi (d - phi) <= s).
  # What it answers: on the look's goals the plans coast between a one-step kick and a
  # one-step catch with the tip 0.01-0.17 mm off the face, and the MuJoCo replay's contact
  # force grows to 0.3 N over that coast where the plan has none; the box then coasts 1.16-1.27x
  # the plan's speed. Looked at on 10 goals of seed 7 (checked after the first step): closed
  # loop STC 5 of 10 against 6 without, CC 8 against 3. A soft landing (`landing_speed_mps`
  # 0.02 and 0.005 m/s) removed the 15 N impact of the approach (the step before the kick)
  # and reached 4 of 10 (STC): not declared. 3 mm was set before the look (a round figure well
  # above its 0.17 mm), not tuned
  no_hover: &no_hover {kind: arm_cito, gap_rate: true, hover_gap_m: 0.003}
  # added on 2026-12-24 (at 5391a7c, before the first run of these columns): the tip starting
  # on the face, 0.1 mm off it (the task's check needs a start outside the box), where the
  # base starts it 1 cm off. What it answers: per knot of the open-loop replays (10 goals of
  # seed 7) the tip's approach, the step before the kick, lands at 9.6-16 N where the plan has
  # no force, and the box starts 1-2 knots late. Looked at on those goals, closed loop checked
  # after the first step: STC 7 of 10 against 6 in the same run (mean error 0.040 against
  # 0.069 rad), CC 3 (2 without, in an earlier run that day); the approach then lands at
  # 0.5-10 N and the box starts on time. 0.1 mm was set before the look, not tuned
  on_face: &on_face {replay: *after_first, scene: {arm: {start: {tip_xyz_m: [0.4399, 0.0, 0.05]}}}}
  # added on 2026-12-24 (at the commit that adds `no_slip_gap_m`, before the first run of these
  # columns): no sliding contact, a tip within 3 mm of the face moving with it, from the face.
  # What it answers: per knot of STC's closed loop from the face (trial 15, 0.20 rad past its
  # goal) the plan slides the tip along the face 0.14-0.3 mm off it, with no force, at 2-6x
  # the face's speed, and in those steps MuJoCo's tip presses 0.75-1.4 N and drags the box to
  # 2-4x the plan's speed. Looked at on 10 goals of seed 7 in one run: closed loop STC 9 of 10
  # against 7, CC 5 against 3 (open loop 5 and 5 against 2 and 1), 8 plans of 10 passing on
  # each. 3 mm was set before the look, the no-hover rule's round figure, not tuned
  no_slip: &no_slip {kind: arm_cito, gap_rate: true, no_slip_gap_m: 0.003}
  # added on 2026-12-24 (after the no-slip columns' full run at aa40650, before the first run
  # of these columns): the same with a soft landing, the tip meeting a face at 0.02 m/s at
  # most (`landing_speed_mps`, the value of the look at the soft landing from 1 cm in
  # Tried and not adopted). What it answers: per knot of a no-slip miss (trial 5, 0.078 rad
  # past its goal, reached open loop) the re-plans back the tip off to 3 mm, where sliding is
  # free, and land it again, 2.5 mm in one step; the landing before the last step presses
  # 0.66 N where the plan has 0.09 and sends the box to 1.9x the plan's speed, which the
  # last step does not catch. Looked at on 20 goals of another seed (8) in one run: closed
  # loop STC 19 of 20 against 16, CC 10 against 3; 16 and 17 plans pass against 18 and 18
  no_slip_landing: &no_slip_landing {<<: *no_slip, landing_speed_mps: 0.02}
conditions:        # the base's two columns as they were, then the same with the new rule
  - name: ipopt_stc_gap_rate
    formulation: {kind: arm_cito, gap_rate: true, friction: *stc}
    solver: *ipopt
  - name: ipopt_cc_gap_rate
    formulation: {kind: arm_cito, gap_rate: true, friction: *cc}
    solver: *ipopt
  - name: ipopt_stc_gap_rate_after_first
    formulation: {kind: arm_cito, gap_rate: true, friction: *stc}
    solver: *ipopt
    task: {replay: *after_first}
  - name: ipopt_cc_gap_rate_after_first
    formulation: {kind: arm_cito, gap_rate: true, friction: *cc}
    solver: *ipopt
    task: {replay: *after_first}
  - name: ipopt_stc_gap_rate_no_hover
    formulation: {<<: *no_hover, friction: *stc}
    solver: *ipopt
    task: {replay: *after_first}
  - name: ipopt_cc_gap_rate_no_hover
    formulation: {<<: *no_hover, friction: *cc}
    solver: *ipopt
    task: {replay: *after_first}
  - name: ipopt_stc_gap_rate_on_face
    formulation: {kind: arm_cito, gap_rate: true, friction: *stc}
    solver: *ipopt
    task: *on_face
  - name: ipopt_cc_gap_rate_on_face
    formulation: {kind: arm_cito, gap_rate: true, friction: *cc}
    solver: *ipopt
    task: *on_face
  - name: ipopt_stc_gap_rate_on_face_no_slip
    formulation: {<<: *no_slip, friction: *stc}
    solver: *ipopt
    task: *on_face
  - name: ipopt_cc_gap_rate_on_face_no_slip
    formulation: {<<: *no_slip, friction: *cc}
    solver: *ipopt
    task: *on_face
  - name: ipopt_stc_gap_rate_on_face_no_slip_soft_landing
    formulation: {<<: *no_slip_landing, friction: *stc}
    solver: *ipopt
    task: *on_face
  - name: ipopt_cc_gap_rate_on_face_no_slip_soft_landing
    formulation: {<<: *no_slip_landing, friction: *cc}
    solver: *ipopt
    task: *on_face
report:
  layout: closed_loop
  metrics: [replay_success, replay_final_error, closed_loop_success, closed_loop_final_error,
            closed_loop_replans, closed_loop_replans_failed, closed_loop_replan_time_median_s,
            closed_loop_replans_in_budget]
