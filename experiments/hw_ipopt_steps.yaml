# What makes the paper's controller by IPOPT slow on the rig's line and letters? The rig
# trials (hw_line.yaml, hw_letters.yaml) stop on runs of slow steps at the line's end and the
# letters' corners; this runs the same controller offline, with no per-step time limit, so
# every step's iterations and time are kept: the hardware NLP (hw_line's model, weights and
# horizon), IPOPT warm-started as hw_line's nlp_stc (JIT), re-solved every 1/30 s (the rig's
# period) on the MuJoCo plant with the simulated rig's physics (hardware/rig_profile.py), no
# camera latency or noise and no push. Declared 2026-12-24 before its first run. Iterations
# are the measure (about 1 ms each here, and the same in every run); the steps whose horizon
# (35 x 0.3 = 10.5 s) reaches past the path's end are counted apart. Run: python -m pipeline
# run experiments/hw_ipopt_steps.yaml (about 2 minutes).
name: hw_ipopt_steps
description: >
  The hardware controller (IPOPT, warm-started) offline on hw_line's line and the letters n, e
  and u, re-solved every 1/30 s on the MuJoCo plant with the rig's physics; every step's
  iterations and time.
seed: 20261216
trials: 1
time_limit_s: 1800

anchors:
  ipopt_warm: &ipopt_warm         # as hw_line.yaml's nlp_stc
    name: ipopt
    tol: 1.0e-6
    max_iter: 1000
    jit: true
    options: {warm_start_init_point: "yes", mu_init: 1.0e-4, warm_start_bound_push: 1.0e-6,
              warm_start_mult_bound_push: 1.0e-6, print_level: 0}
  stc: &stc {kind: qs_nlp, friction: {kind: stc, form: smooth, eps: 0.01, slack_weight: 1000}}

task:
  kind: qs_mpc
  slider: {side: 0.1, mass: 1.0, mu_ground: 0.4, mu_pusher: 0.3}   # as hw_line.yaml
  limits: {fn_max: 2.0, dpy_max: 0.1, py_max: 0.045}
  weights:
    q: [30.0, 30.0, 1.0, 0.0]
    q_n: [6000.0, 6000.0, 200.0, 0.0]
    r: [0.1, 0.1, 0.001]
  horizon: {n: 35, h: 0.3}
  control_period_s: 0.0333333333  # the rig's 30 Hz
  reference: {kind: line, length_m: 0.5, speed_mps: 0.05}
  perturbation: [0.0, 0.0, 0.0, 0.0]
  initial_control: feasible
  success: {final_error_m: 0.05, workspace_m: 0.5, max_off_face_s: 5.0, slip_threshold: 1.0e-3}
  plant: {kind: mujoco}           # the simulated rig's physics

conditions:
  - name: line
    formulation: *stc
    solver: *ipopt_warm
  - name: letter_n
    formulation: *stc
    solver: *ipopt_warm
    task: {reference: {kind: path, file: paths/letter_n.csv, speed_mps: 0.04}}
  - name: letter_e
    formulation: *stc
    solver: *ipopt_warm
    task: {reference: {kind: path, file: paths/letter_e.csv, speed_mps: 0.04}}
  - name: letter_u
    formulation: *stc
    solver: *ipopt_warm
    task: {reference: {kind: path, file: paths/letter_u.csv, speed_mps: 0.04}}

  # added on 2026-12-24 after the first run showed the steps growing over each path's last
  # 10.5 s (the horizon's length: 35 x 0.3 s): the same paths with the reference carried on
  # past the end (task.reference.after_end: continue), so no knot of a horizon is at rest
  - name: line_continue
    formulation: *stc
    solver: *ipopt_warm
    task: {reference: {kind: line, length_m: 0.5, speed_mps: 0.05, after_end: continue}}
  - name: letter_n_continue
    formulation: *stc
    solver: *ipopt_warm
    task: {reference: {kind: path, file: paths/letter_n.csv, speed_mps: 0.04, after_end: continue}}
  - name: letter_e_continue
    formulation: *stc
    solver: *ipopt_warm
    task: {reference: {kind: path, file: paths/letter_e.csv, speed_mps: 0.04, after_end: continue}}
  - name: letter_u_continue
    formulation: *stc
    solver: *ipopt_warm
    task: {reference: {kind: path, file: paths/letter_u.csv, speed_mps: 0.04, after_end: continue}}

report:
  baseline: line
  pairs: [[line_continue, line], [letter_n_continue, letter_n], [letter_e_continue, letter_e],
          [letter_u_continue, letter_u]]
  metrics: [step_iterations_median, step_iterations_median_before_end,
            step_iterations_median_past_end, solve_time_median_s, solve_time_p90_s,
            solve_time_max_s, tracking_error_mean_m, final_error_m, mode_agreement]
