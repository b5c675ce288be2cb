# What the paper only claims (section 3.2): with STC contact activation "the number of contact
# pairs would not be an issue", so every detected surface can be a candidate. Table 1's
# translation task with 4, 8, 16 and 32 candidates between the tip and points of the box's
# four vertical faces (1, 2, 4 or 8 points a face: the centre; then lateral offsets of +-25 mm;
# +-12.5 and +-37.5 mm; the same at +-20 mm up and down), with and without activation, IPOPT
# and SNOPT, on the same goals; `make candidates` draws success, time and active pairs against
# the candidate count (results/candidates.png/pdf), today's columns and the paper's setup
# (IFOPT's solver settings, activation as written) as separate lines. Everything else as
# table1_contact_activation.yaml. Walls and obstacles near the path (distance-triggered pairs
# between the box and the environment) are not in the study: the scene has no environment
# bodies yet.
extends: table1_contact_activation.yaml
name: contact_candidates
description: >
  Table 1's translation task with 4 to 32 contact candidates on the box's faces, with and
  without STC contact activation, IPOPT and SNOPT.
trials: 20

anchors:                            # as in table1_contact_activation.yaml
  # derivatives: compiled_stages added after the first runs, as there (see its note)
  ipopt: &ipopt {name: ipopt, tol: 1.0e-6, max_iter: 3000, derivatives: compiled_stages, options: {mu_strategy: adaptive}}
  # constraint_block_columns: 64 added on 2026-12-17 (10d8455) after the 20-goal runs, as on Table 1's
  # activation half (see its note), on every SNOPT column: one binding moves rows x n
  # derivative numbers through Python at each call, and both grow with the candidates, so the
  # one-block rows timed that exchange along with SNOPT; it changes SNOPT's path, so every
  # SNOPT column was rerun
  snopt: &snopt {name: snopt, tol: 1.0e-6, max_iter: 3000, derivatives: compiled_stages, constraint_block_columns: 64}
  stc: &stc {kind: stc, form: smooth, eps: 0.01, slack_weight: 1.0e4}
  ca: &ca {task: state, form: smooth, eps: 0.01}
  none: &none {task: none}
  # the paper's setup, as in table1_contact_activation.yaml (declared 2026-12-23, before its
  # first run here): IFOPT's IPOPT and SNOPT settings, activation (5) as written
  ipopt_paper: &ipopt_paper
    {name: ipopt, tol: 1.0e-3, max_iter: 3000, derivatives: compiled_stages,
     options: {hessian_approximation: limited-memory, constr_viol_tol: 1.0e-4,
               linear_solver: mumps, jacobian_approximation: exact}}
  snopt_paper: &snopt_paper
    {name: snopt, tol: 1.0e-3, max_iter: 1000, derivatives: compiled_stages,
     constraint_block_columns: 64,
     options: {Major optimality tolerance: 1.0e-2, Minor feasibility tolerance: 1.0e-3,
               Iterations limit: 200000, Derivative option: 1, Verify level: 3}}
  ca_written: &ca_written {task: state, form: literal, complementarity: replaced}
  # the candidate sets
  pairs4: &pairs4
    [{face: "-x"},
     {face: "+x"},
     {face: "-y"},
     {face: "+y"}]
  pairs8: &pairs8
    [{face: "-x", lateral_m: -0.025},
     {face: "-x", lateral_m: 0.025},
     {face: "+x", lateral_m: -0.025},
     {face: "+x", lateral_m: 0.025},
     {face: "-y", lateral_m: -0.025},
     {face: "-y", lateral_m: 0.025},
     {face: "+y", lateral_m: -0.025},
     {face: "+y", lateral_m: 0.025}]
  pairs16: &pairs16
    [{face: "-x", lateral_m: -0.0375},
     {face: "-x", lateral_m: -0.0125},
     {face: "-x", lateral_m: 0.0125},
     {face: "-x", lateral_m: 0.0375},
     {face: "+x", lateral_m: -0.0375},
     {face: "+x", lateral_m: -0.0125},
     {face: "+x", lateral_m: 0.0125},
     {face: "+x", lateral_m: 0.0375},
     {face: "-y", lateral_m: -0.0375},
     {face: "-y", lateral_m: -0.0125},
     {face: "-y", lateral_m: 0.0125},
     {face: "-y", lateral_m: 0.0375},
     {face: "+y", lateral_m: -0.0375},
     {face: "+y", lateral_m: -0.0125},
     {face: "+y", lateral_m: 0.0125},
     {face: "+y", lateral_m: 0.0375}]
  pairs32: &pairs32
    [{face: "-x", lateral_m: -0.0375, vertical_m: -0.02},
     {face: "-x", lateral_m: -0.0375, vertical_m: 0.02},
     {face: "-x", lateral_m: -0.0125, vertical_m: -0.02},
     {face: "-x", lateral_m: -0.0125, vertical_m: 0.02},
     {face: "-x", lateral_m: 0.0125, vertical_m: -0.02},
     {face: "-x", lateral_m: 0.0125, vertical_m: 0.02},
     {face: "-x", lateral_m: 0.0375, vertical_m: -0.02},
     {face: "-x", lateral_m: 0.0375, vertical_m: 0.02},
     {face: "+x", lateral_m: -0.0375, vertical_m: -0.02},
     {face: "+x", lateral_m: -0.0375, vertical_m: 0.02},
     {face: "+x", lateral_m: -0.0125, vertical_m: -0.02},
     {face: "+x", lateral_m: -0.0125, vertical_m: 0.02},
     {face: "+x", lateral_m: 0.0125, vertical_m: -0.02},
     {face: "+x", lateral_m: 0.0125, vertical_m: 0.02},
     {face: "+x", lateral_m: 0.0375, vertical_m: -0.02},
     {face: "+x", lateral_m: 0.0375, vertical_m: 0.02},
     {face: "-y", lateral_m: -0.0375, vertical_m: -0.02},
     {face: "-y", lateral_m: -0.0375, vertical_m: 0.02},
     {face: "-y", lateral_m: -0.0125, vertical_m: -0.02},
     {face: "-y", lateral_m: -0.0125, vertical_m: 0.02},
     {face: "-y", lateral_m: 0.0125, vertical_m: -0.02},
     {face: "-y", lateral_m: 0.0125, vertical_m: 0.02},
     {face: "-y", lateral_m: 0.0375, vertical_m: -0.02},
     {face: "-y", lateral_m: 0.0375, vertical_m: 0.02},
     {face: "+y", lateral_m: -0.0375, vertical_m: -0.02},
     {face: "+y", lateral_m: -0.0375, vertical_m: 0.02},
     {face: "+y", lateral_m: -0.0125, vertical_m: -0.02},
     {face: "+y", lateral_m: -0.0125, vertical_m: 0.02},
     {face: "+y", lateral_m: 0.0125, vertical_m: -0.02},
     {face: "+y", lateral_m: 0.0125, vertical_m: 0.02},
     {face: "+y", lateral_m: 0.0375, vertical_m: -0.02},
     {face: "+y", lateral_m: 0.0375, vertical_m: 0.02}]

conditions: []
grids:
  - name: "p4-{formulation.activation.task}-{solver.name}"
    base:
      task: {scene: {pairs: *pairs4}}
      formulation: {kind: arm_cito, friction: *stc}
    axes:
      formulation.activation: [*ca, *none]
      solver: [*ipopt, *snopt]
  - name: "p8-{formulation.activation.task}-{solver.name}"
    base:
      task: {scene: {pairs: *pairs8}}
      formulation: {kind: arm_cito, friction: *stc}
    axes:
      formulation.activation: [*ca, *none]
      solver: [*ipopt, *snopt]
  - name: "p16-{formulation.activation.task}-{solver.name}"
    base:
      task: {scene: {pairs: *pairs16}}
      formulation: {kind: arm_cito, friction: *stc}
    axes:
      formulation.activation: [*ca, *none]
      solver: [*ipopt, *snopt]
  - name: "p32-{formulation.activation.task}-{solver.name}"
    base:
      task: {scene: {pairs: *pairs32}}
      formulation: {kind: arm_cito, friction: *stc}
    axes:
      formulation.activation: [*ca, *none]
      solver: [*ipopt, *snopt]
  # the paper's setup (`make candidates` runs both), named paper-pN-..., on the first 10 of
  # the same 20 goals (max_trials, set on 2026-12-24 before any full run: its first 12 trials
  # took 20 s each on 4 candidates, so 20 goals a point came to about 4.5 h on two workers)
  - name: "paper-p4-{formulation.activation.task}-{solver.name}"
    base:
      task: {scene: {pairs: *pairs4}}
      max_trials: 10
      formulation: {kind: arm_cito, friction: *stc}
    axes:
      formulation.activation: [*ca_written, *none]
      solver: [*ipopt_paper, *snopt_paper]
  - name: "paper-p8-{formulation.activation.task}-{solver.name}"
    base:
      task: {scene: {pairs: *pairs8}}
      max_trials: 10
      formulation: {kind: arm_cito, friction: *stc}
    axes:
      formulation.activation: [*ca_written, *none]
      solver: [*ipopt_paper, *snopt_paper]
  - name: "paper-p16-{formulation.activation.task}-{solver.name}"
    base:
      task: {scene: {pairs: *pairs16}}
      max_trials: 10
      formulation: {kind: arm_cito, friction: *stc}
    axes:
      formulation.activation: [*ca_written, *none]
      solver: [*ipopt_paper, *snopt_paper]
  - name: "paper-p32-{formulation.activation.task}-{solver.name}"
    base:
      task: {scene: {pairs: *pairs32}}
      max_trials: 10
      formulation: {kind: arm_cito, friction: *stc}
    axes:
      formulation.activation: [*ca_written, *none]
      solver: [*ipopt_paper, *snopt_paper]

report:
  figures: [candidates.png]   # drawn from these rows by `make reproduce`
  baseline: p4-none-ipopt
  layout: rows
  pairs: [[p4-state-ipopt, p4-none-ipopt], [p8-state-ipopt, p8-none-ipopt],
          [p16-state-ipopt, p16-none-ipopt], [p32-state-ipopt, p32-none-ipopt],
          [p4-state-snopt, p4-none-snopt], [p8-state-snopt, p8-none-snopt],
          [p16-state-snopt, p16-none-snopt], [p32-state-snopt, p32-none-snopt],
          [paper-p4-state-ipopt, paper-p4-none-ipopt], [paper-p8-state-ipopt, paper-p8-none-ipopt],
          [paper-p16-state-ipopt, paper-p16-none-ipopt],
          [paper-p32-state-ipopt, paper-p32-none-ipopt],
          [paper-p4-state-snopt, paper-p4-none-snopt], [paper-p8-state-snopt, paper-p8-none-snopt],
          [paper-p16-state-snopt, paper-p16-none-snopt],
          [paper-p32-state-snopt, paper-p32-none-snopt]]
  time_shift_s: 0.1
  metrics: [active_pairs, phantom_force_max_n, box_final_error_m]
  paper: null                       # the paper gives no figures for this
