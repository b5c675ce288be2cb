# Benchmark variant (make bench, part 4): real-time iterations from the nominal guess, without
# the IPOPT solve of the episode's first problem.
extends: ../fig3_line.yaml
name: bench_mpc_no_initial_solve
condition_changes:
  nlp_stc_rti: {initial_solver: null}
