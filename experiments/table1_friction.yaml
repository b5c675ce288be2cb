# Table 1, right half (paper section 4.1, "Friction Model"): a UR3e pushes a box that turns
# about a vertical revolute joint through its centre; the one contact pair is the centre of the
# face towards the robot, which is in line with the box's centre, so the box can only be turned
# by friction. STC friction (8) against CC friction (1), each with IPOPT and SNOPT, 100 goals.
# Every parameter, tolerance and limit below was declared before the first full run and is the
# same for every column.
name: table1_friction
description: >
  Rotation-only dynamic pushing (N = 20, h = 0.05 s, backward Euler, w1 = 1, w2 = 1e4), from
  the trivial guess; STC friction (smooth same-sign trigger, eps = 0.01 m/s) vs CC friction,
  with IPOPT and SNOPT.
seed: 20261216
trials: 100
time_limit_s: 120         # per trial (s): above the paper's largest converged time, 94.7 s

task:
  kind: arm_pushing
  scene: &scene
    motion: rotation
    table_height_m: 0.0             # the base stands on the table top
    tip: {offset_m: 0.05, radius_m: 0.01}
    box: {side_m: 0.1, mass_kg: 0.6, start_xy_m: [0.5, 0.0], mu_robot: 0.6, mu_ground: 0.2}
    arm:
      base_xyz_m: [0.0, 0.0, 0.0]
      base_yaw_rad: 0.0
      start:                        # the paper gives none: the tip 1 cm in front of the face
        tip_xyz_m: [0.43, 0.0, 0.05]
        tool_axis: [1.0, 0.0, 0.0]  # the tool pointing at the box
        seed_q_rad: [-0.47, -0.82, 1.95, -1.14, 1.10, -3.12]   # elbow up, wrist down
    pairs:
      - {face: "-x"}                # the centre of the face towards the robot
  horizon: {n: 20, h: 0.05}         # knots, s
  limits:
    final_box_speed: 1.0e-3         # rad/s at the last knot
  goal:
    angle: {low: -1.0, high: 1.0}   # rad
  success: &success
    position_tol_m: 1.0e-3
    angle_tol_rad: 1.0e-3
    speed_tol: 1.1e-3               # the NLP's bound with room for the solver's tolerance
    slack_tol: 1.0e-4
    complementarity_tol: 1.0e-4     # m N
    contact_tol_m: 1.0e-3
    force_tol_n: 1.0e-2
    slip_threshold_mps: 1.0e-3
    penetration_tol: 1.0e-6         # the tip inside the box, a fraction of its half side
                                    # (added 2026-12-23: the largest among the shipped
                                    # successes is 4e-7, so none changes)
  # impulse consistency (pipeline.tasks.arm_impulses; a metric, not part of success; declared
  # 2026-12-23 before any run of it): a pair carrying force over a step touches for at least
  # half the step, and the box's point leaves along the push at most 0.02 m/s faster than the
  # tip, the speed at which the gap opens by contact_tol_m within one 50 ms step
  impulses: {contact_fraction_min: 0.5, separation_speed_tol_mps: 0.02}
  replay:                           # MuJoCo, its own row of the table (not part of success)
    plant: {kind: mujoco_arm, timestep_s: 5.0e-4, bandwidth_rad_s: 60.0, damping_ratio: 1.0,
            box_joints: planned, cone: elliptic}
    position_tol_m: 0.02
    angle_tol_rad: 0.05
    free_box: true                  # the extra: the same replay with a free box

anchors:
  # derivatives: compiled_stages on every IPOPT and SNOPT column (added 2026-12-16 after the
  # first runs, for speed alone: the derivatives are CasADi's own to 1e-14, assembled from one
  # stage's compiled functions, 12 -> 4 ms an IPOPT iteration on the rotation task; rounding
  # changes the iteration paths, so every column was rerun)
  # IPOPT with its adaptive barrier update, on every IPOPT column: in a trial of 5 rotation
  # goals before any full run, the default monotone update took median 565 (STC) and ~300 (CC)
  # iterations, the adaptive one 177 and 89, every solve converged either way; the *_monotone
  # columns keep IPOPT's defaults, on both sides
  ipopt: &ipopt {name: ipopt, tol: 1.0e-6, max_iter: 3000, derivatives: compiled_stages, options: {mu_strategy: adaptive}}
  ipopt_monotone: &ipopt_monotone {name: ipopt, tol: 1.0e-6, max_iter: 3000, derivatives: compiled_stages}    # IPOPT's default iteration limit
  snopt: &snopt {name: snopt, tol: 1.0e-6, max_iter: 3000, derivatives: compiled_stages}    # major iterations
  # SNOPT with rook pivoting in its LU factors (native option; the default is partial
  # pivoting), declared on 2026-12-17 (2297e57) on both friction laws before its run on the 100 goals:
  # most of the SNOPT columns' failures are info 44 (an ill-conditioned null-space basis), the
  # remedy SNOPT's guide gives. Chosen after two looks: rook and complete pivoting on 5 of
  # snopt_stc's info-44 goals (rook rescued 4), then rook against the default on goals 0-29 of
  # both columns in one run (STC 29 against 26 of 30, CC 29 against 30)
  snopt_lu_rook: &snopt_lu_rook {<<: *snopt, options: {LU rook pivoting: 0}}
  stc: &stc {kind: stc, form: smooth, eps: 0.01, slack_weight: 1.0e4}
  cc: &cc {kind: cc, slack_weight: 1.0e4}
  # The paper's setup (declared 2026-12-23, before its first full run; `make table1`), as in
  # table1_contact_activation.yaml, where each setting's source is given: IPOPT and SNOPT as
  # IFOPT sets them, the friction laws unchanged; one SNOPT block, as on today's SNOPT columns
  ipopt_paper: &ipopt_paper
    {name: ipopt, tol: 1.0e-3, max_iter: 3000, derivatives: compiled_stages,
     options: {hessian_approximation: limited-memory, constr_viol_tol: 1.0e-4,
               linear_solver: mumps, jacobian_approximation: exact}}
  ipopt_paper_monotone: &ipopt_paper_monotone
    {name: ipopt, tol: 1.0e-3, max_iter: 3000, derivatives: compiled_stages,
     options: {hessian_approximation: limited-memory, constr_viol_tol: 1.0e-4,
               linear_solver: mumps, jacobian_approximation: exact, mu_strategy: monotone}}
  snopt_paper: &snopt_paper
    {name: snopt, tol: 1.0e-3, max_iter: 1000, derivatives: compiled_stages,
     options: {Major optimality tolerance: 1.0e-2, Minor feasibility tolerance: 1.0e-3,
               Iterations limit: 200000, Derivative option: 1, Verify level: 3}}

conditions:
  - name: ipopt_stc
    formulation: {kind: arm_cito, friction: *stc}
    solver: *ipopt
  - name: ipopt_cc
    formulation: {kind: arm_cito, friction: *cc}
    solver: *ipopt
  - name: ipopt_monotone_stc
    formulation: {kind: arm_cito, friction: *stc}
    solver: *ipopt_monotone
  - name: ipopt_monotone_cc
    formulation: {kind: arm_cito, friction: *cc}
    solver: *ipopt_monotone
  - name: snopt_stc
    formulation: {kind: arm_cito, friction: *stc}
    solver: *snopt
  - name: snopt_cc
    formulation: {kind: arm_cito, friction: *cc}
    solver: *snopt
  - name: snopt_stc_lu_rook
    formulation: {kind: arm_cito, friction: *stc}
    solver: *snopt_lu_rook
  - name: snopt_cc_lu_rook
    formulation: {kind: arm_cito, friction: *cc}
    solver: *snopt_lu_rook

  # Table 1 as the paper ran it (`make table1`)
  - name: paper_ipopt_stc
    formulation: {kind: arm_cito, friction: *stc}
    solver: *ipopt_paper
  - name: paper_ipopt_cc
    formulation: {kind: arm_cito, friction: *cc}
    solver: *ipopt_paper
  - name: paper_snopt_stc
    formulation: {kind: arm_cito, friction: *stc}
    solver: *snopt_paper
  - name: paper_snopt_cc
    formulation: {kind: arm_cito, friction: *cc}
    solver: *snopt_paper
  # the paper's setup with IPOPT's monotone barrier update, both sides
  - name: paper_monotone_ipopt_stc
    formulation: {kind: arm_cito, friction: *stc}
    solver: *ipopt_paper_monotone
  - name: paper_monotone_ipopt_cc
    formulation: {kind: arm_cito, friction: *cc}
    solver: *ipopt_paper_monotone

report:
  baseline: ipopt_cc
  layout: table1
  pairs: [[ipopt_stc, ipopt_cc], [snopt_stc, snopt_cc], [ipopt_monotone_stc, ipopt_monotone_cc],
          [snopt_stc_lu_rook, snopt_cc_lu_rook]]
  time_shift_s: 0.1
  metrics: [replay_success, replay_final_error, box_final_error_rad, friction_violation_max_n, normal_force_max_n,
            friction_split_max_n, phantom_force_max_n]
  setups:                           # Table 1 three ways: the paper's figures, then these
    columns: [IPOPT STCs, IPOPT CCs, SNOPT STCs, SNOPT CCs]
    paper_figures: [ipopt_stc, ipopt_cc, snopt_stc, snopt_cc]
    rows:
      the paper's setup: [paper_ipopt_stc, paper_ipopt_cc, paper_snopt_stc, paper_snopt_cc]
      the paper's setup, IPOPT's monotone barrier: [paper_monotone_ipopt_stc,
                          paper_monotone_ipopt_cc, paper_snopt_stc, paper_snopt_cc]
      today's strict setup: [ipopt_stc, ipopt_cc, snopt_stc, snopt_cc]
    claims:                         # the paper's section 4.1, each half on its own
      - {claim: "STC friction is faster than CC with IPOPT", better: IPOPT STCs,
         than: IPOPT CCs, faster: true}
      - {claim: "STC friction is more robust than CC with IPOPT", better: IPOPT STCs,
         than: IPOPT CCs, more_successful: true}
      - {claim: "STC friction is faster than CC with SNOPT", better: SNOPT STCs,
         than: SNOPT CCs, faster: true}
      - {claim: "STC friction is more robust than CC with SNOPT", better: SNOPT STCs,
         than: SNOPT CCs, more_successful: true}
  paper:                            # Table 1, right half (AMD Ryzen 7 2700X)
    ipopt_stc: {time_avg_s: 20.09, time_min_s: 4.39, time_max_s: 50.67, success_rate: 0.99}
    ipopt_cc:  {time_avg_s: 25.85, time_min_s: 1.96, time_max_s: 94.70, success_rate: 0.90}
    snopt_stc: {time_avg_s: 6.45,  time_min_s: 0.78, time_max_s: 49.71, success_rate: 0.74}
    snopt_cc:  {time_avg_s: 18.05, time_min_s: 0.88, time_max_s: 85.52, success_rate: 0.38}
