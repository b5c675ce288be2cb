# Benchmark variant (make bench, part 4): the paper's controller with JIT-compiled functions.
extends: ../fig3_line.yaml
name: bench_mpc_jit
condition_changes:
  nlp_stc: {solver: {jit: true}}
