# The start-face study of Table 1's translation task (issue: the paper gives no start
# configuration, and quick trials showed that the face the tip starts behind decides whether an
# activation gap appears). The same goals, formulation, solver settings and tolerances as
# table1_contact_activation.yaml; only the arm's start changes: the tip 2 cm beside the -y face,
# the tool pointing along +y (a side face: n^T d = 0 at the start for goals straight ahead).
# A start behind the far (+x) face is not in the study: at x = 0.57 m the arm is at the edge of
# its reach (elbow within 0.15 rad of straight) with the tool at most pointing down.
extends: table1_contact_activation.yaml
name: table1_start_faces
description: >
  Table 1's translation task (contact activation) with the tip starting beside the -y face
  instead of behind the -x face; IPOPT with and without STC contact activation.
task:
  scene:
    arm:
      start:
        tip_xyz_m: [0.5, -0.07, 0.05]
        tool_axis: [0.0, 1.0, 0.0]
        seed_q_rad: [-3.3, -3.19, -0.03, -2.29, 3.04, -2.21]
anchors:                            # as in table1_contact_activation.yaml
  # derivatives: compiled_stages added after the first runs, as there (see its note)
  ipopt: &ipopt {name: ipopt, tol: 1.0e-6, max_iter: 3000, derivatives: compiled_stages, options: {mu_strategy: adaptive}}
  stc: &stc {kind: stc, form: smooth, eps: 0.01, slack_weight: 1.0e4}
  ca: &ca {task: state, form: smooth, eps: 0.01}
conditions:
  - name: ipopt_with_ca
    formulation: {kind: arm_cito, friction: *stc, activation: *ca}
    solver: *ipopt
  - name: ipopt_without_ca
    formulation: {kind: arm_cito, friction: *stc}
    solver: *ipopt
report:
  baseline: ipopt_without_ca
  layout: table1
  pairs: [[ipopt_with_ca, ipopt_without_ca]]
  time_shift_s: 0.1
  metrics: [box_final_error_m, phantom_force_max_n, active_pairs]
  paper: null                       # the paper has no such study
