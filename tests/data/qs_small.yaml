# A small quasi-static planning experiment for the tests.
name: qs_small
seed: 11
trials: 2
time_limit_s: 30
task:
  kind: qs_planning
  weights: {q: [30.0, 30.0, 1.0, 0.0], q_n: [6000.0, 6000.0, 200.0, 0.0], r: [0.5, 0.5, 0.005]}
  horizon: {n: 35, h: 0.1}
  goal:
    x: {low: 0.10, high: 0.20}
    y: {low: -0.03, high: 0.03}
    theta: {low: -0.2, high: 0.2}
  success: {position_tol_m: 0.01, orientation_tol_rad: 0.1, friction_tol: 1.0e-3}
conditions:
  - name: stc_smooth-ipopt
    formulation: {kind: qs_nlp, friction: {kind: stc, form: smooth, eps: 0.01, slack_weight: 1000}}
    solver: {name: ipopt}
  - name: cc-ipopt
    formulation: {kind: qs_nlp, friction: {kind: cc, slack_weight: 1000}}
    solver: {name: ipopt}
report: {baseline: cc-ipopt}
