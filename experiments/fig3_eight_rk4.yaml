# Why the NLP cuts inside the eight's circles: (9b) steps the dynamics with explicit Euler over
# h = 0.3 s, during which the slider turns by about 0.09 rad, so the model's straight chords
# overshoot the plant's curved motion. The same controller with one RK4 step per interval
# (the input still held) isolates that discretisation error.
extends: fig3_eight.yaml
name: fig3_eight_rk4
description: >
  As fig3_eight, NLP-STC with explicit Euler (9b) against the same NLP with an RK4 step.
anchors:
  stc: &stc {kind: qs_nlp, friction: {kind: stc, form: smooth, eps: 0.01, slack_weight: 1000}}
  ipopt_warm: &ipopt_warm
    name: ipopt
    tol: 1.0e-6
    max_iter: 1000
    options: {warm_start_init_point: "yes", mu_init: 1.0e-4, warm_start_bound_push: 1.0e-6,
              warm_start_mult_bound_push: 1.0e-6, print_level: 0}
conditions:
  - name: nlp_stc
    formulation: *stc
    solver: *ipopt_warm
  - name: nlp_stc_rk4
    formulation: {<<: *stc, integrator: rk4}
    solver: *ipopt_warm
report:
  baseline: nlp_stc
