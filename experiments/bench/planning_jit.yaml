# Benchmark variant (make bench, part 1): the planning NLPs of the fastest STC form and of CC
# with JIT-compiled functions (gcc -O3), against the same conditions without.
extends: ../qs_planning.yaml
name: bench_planning_jit
condition_changes:
  stc_smooth-ipopt: {solver: {jit: true}}
  cc-ipopt: {solver: {jit: true}}
