# A short closed-loop path for the tests: the waypoints of paths/hook.csv at 0.05 m/s,
# h = 0.3 s, N = 10 (the reference is a data file the experiment names).
name: path_small
seed: 5
trials: 1
time_limit_s: 120
task:
  kind: qs_mpc
  weights: {q: [30.0, 30.0, 1.0, 0.0], q_n: [6000.0, 6000.0, 200.0, 0.0], r: [0.5, 0.5, 0.005]}
  horizon: {n: 10, h: 0.3}
  reference: {kind: path, file: paths/hook.csv, speed_mps: 0.05}
  perturbation: [0.0, 0.005, 0.05, 0.0]
  initial_control: feasible
  success: {final_error_m: 0.03, workspace_m: 0.1, max_off_face_s: 0.5}
  record: false
conditions:
  - name: nlp_stc
    formulation: {kind: qs_nlp, friction: {kind: stc, form: smooth, eps: 0.01, slack_weight: 1000}}
    solver: {name: ipopt, options: {print_level: 0}}
