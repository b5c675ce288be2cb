# A short closed-loop line for the tests: 0.1 m at 0.05 m/s, h = 0.3 s, N = 10.
name: mpc_small
seed: 5
trials: 1
time_limit_s: 120
task:
  kind: qs_mpc
  weights: {q: [30.0, 30.0, 1.0, 0.0], q_n: [6000.0, 6000.0, 200.0, 0.0], r: [0.5, 0.5, 0.005]}
  horizon: {n: 10, h: 0.3}
  reference: {kind: line, length_m: 0.1, speed_mps: 0.05}
  perturbation: [0.0, 0.01, 0.1, 0.0]
  initial_control: feasible
  success: {final_error_m: 0.03, workspace_m: 0.1, max_off_face_s: 0.5}
conditions:
  - name: nlp_stc
    formulation: {kind: qs_nlp, friction: {kind: stc, form: smooth, eps: 0.01, slack_weight: 1000}}
    solver: {name: ipopt}
  - name: nlp_stc_rti
    formulation: {kind: qs_nlp, friction: {kind: stc, form: smooth, eps: 0.01, slack_weight: 1000}}
    solver: {name: sqp, max_iter: 2, real_time_iteration: true, hessian: gauss_newton,
             options: {qpsol: hpipm, print_iteration: false, print_header: false,
                       print_status: false}}
  - name: nlp_stc_rti_init    # the same, its first plan converged by IPOPT
    formulation: {kind: qs_nlp, friction: {kind: stc, form: smooth, eps: 0.01, slack_weight: 1000}}
    solver: {name: sqp, max_iter: 2, real_time_iteration: true, hessian: gauss_newton,
             options: {qpsol: hpipm, print_iteration: false, print_header: false,
                       print_status: false}}
    initial_solver: {name: ipopt, options: {mu_init: 1.0e-4, print_level: 0}}
  - name: miqp
    formulation: {kind: qs_miqp, sections: [1, 3, 3, 3], mode_weights: [0, 0.1, 0.1, 0.1],
                  condensed: true}
    solver: {name: scip}
