# Benchmark variant (make bench, part 4): the paper's controller without IPOPT's warm-start
# options (it still starts from the shifted last solution, with IPOPT's default barrier).
extends: ../fig3_line.yaml
name: bench_mpc_no_warm_start_options
condition_changes:
  nlp_stc: {solver: {options: {warm_start_init_point: null, mu_init: null,
                               warm_start_bound_push: null, warm_start_mult_bound_push: null}}}
