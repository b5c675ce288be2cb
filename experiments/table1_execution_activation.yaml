# Why Table 1's activation plans fail in MuJoCo (`make table1-execution`): the paper's two IPOPT
# columns of the activation half, each plan replayed as today (the PD law in MuJoCo) and in
# five ways that each remove one cause of the final error (pipeline.tasks.arm_execution):
# no tracking error; no contact model; no discretisation, under the plan's torques and with the
# arm on the plan's path; only the slide. The plans, their
# checks and the plain replay are table1_contact_activation.yaml's, seed and goals included,
# so rows pair with its reference trial by trial. Declared 2026-12-23 before the first run.
extends: table1_contact_activation.yaml
name: table1_execution_activation
description: >
  The paper's IPOPT columns of Table 1's activation half, each plan replayed in MuJoCo as
  today, as a UR3e's servoj would drive it, and in five ways that each remove one cause
  of its final error.
keep_conditions: [paper_ipopt_with_ca, paper_ipopt_without_ca]
task:
  replay:
    # also the arm as a UR3e's controller drives it: servoj targets every 2 ms at URScript's
    # defaults (lookahead 0.1 s, gain 300), no torque feed-forward (plants.arm_box_mujoco)
    plant: {servoj: {period_s: 0.002, lookahead_time_s: 0.1, gain: 300.0}}
    servoj: true
    # the fine steps: ten sub-steps per plan step (h = 5 ms), each the planner's one-stage NLP
    # with the torques fixed (fine_step) or the arm on the plan's path (fine_step_kinematic),
    # every slack at most 1e-6 (phi fn within 1e-6 m N, a hundredth of the plan checks'
    # complementarity_tol), solved by IPOPT to 1e-8 within 1000 iterations, its log off
    # (400 solves a plan); a sub-step it cannot solve ends that replay
    # (cause_*_substeps_solved says where)
    causes: {modes: [kinematic_arm, plan_forces, fine_step, fine_step_kinematic, released],
             refine: 10, slack_max: 1.0e-6, solver: {name: ipopt, tol: 1.0e-8, max_iter: 1000,
                                  options: {print_level: 0}}}
report:
  baseline: paper_ipopt_without_ca
  layout: execution                # the decomposition's table (pipeline.tasks.arm_execution_layout)
  setups: null
  pairs: [[paper_ipopt_with_ca, paper_ipopt_without_ca]]
  metrics: [replay_success, replay_final_error, replay_contact_joint_error_max_rad,
            replay_servoj_success, replay_servoj_final_error,
            replay_servoj_contact_joint_error_max_rad, cause_kinematic_arm_success,
            cause_kinematic_arm_final_error, cause_plan_forces_success,
            cause_plan_forces_final_error, cause_fine_step_success, cause_fine_step_final_error,
            cause_fine_step_kinematic_success, cause_fine_step_kinematic_final_error,
            cause_released_success, cause_released_final_error, impulse_consistent]
