# Benchmark variant (make bench, part 4): real-time iterations with one SQP iteration per
# control step instead of two.
extends: ../fig3_line.yaml
name: bench_mpc_rti_one_iteration
condition_changes:
  nlp_stc_rti: {solver: {max_iter: 1}}
