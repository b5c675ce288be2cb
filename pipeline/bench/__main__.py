"""Benchmarks (`make bench`): speed figures measured side by side in one run, one thread.
Variants of the timed conditions are declared as YAML under experiments/bench/.

1. Per-solve time of every qs_planning condition's formulation and solver (and its declared
   variants: IPOPT with JIT-compiled functions for the best STC form and CC), N = 35, static
   initial guess, on the same goals; IPOPT on the same friction model is the baseline of each
   ratio.
2. The pipeline's own time per trial (sampling, dispatch, storing, recording; the solver build
   counted apart) against the median trial time, over a real qs_planning run (every
   condition, a few trials each).
3. A fully cached re-run of a 100-trial experiment, as a user runs it (CLI, new process).
4. Closed-loop MPC per control step (fig3_line): every controller of the YAML, plus its declared
   variants (NLP-STC without its warm-start options and with JIT; real-time iterations with one
   iteration per step and without the initial solve), on the same perturbed starts of the
   exact plant; tracking and mode agreement beside the times, since a fast scheme must track
   as well as the converged IPOPT controller. Episodes go round-robin over the controllers.
5. Table 1's columns (the UR3e pushing tasks) on the same goals, with the STC / CC and
   CA / no-CA time ratios beside the paper's.
6. The hardware stage against the simulated rig in real time (hw_line.yaml's conditions): per
   step compute mean and p99, deadline misses, tracking, each scheme's time over IPOPT's.

Targets: best reliable STC form at a median <= 10 ms per solve; pipeline time under 10% of the
median trial time; cached re-run of 100 trials under 10 s; NLP-STC median <= 2 ms and p99 <= 10
ms per control step; an open MIQP solver at a median <= 50 ms per step; IPOPT's STC columns of
Table 1 at >= 99% success and <= 0.5 s average over converged runs, SNOPT's at >= 95% and <= 1 s;
real-time iterations at <= 0.25x IPOPT's step time, p99 under the period, misses under 0.1%.
Nothing is asserted.
"""
from __future__ import annotations

import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_v] = "1"

import argparse  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
from pathlib import Path  # noqa: E402

from pipeline.bench import hardware, mpc, overhead, solves, table1  # noqa: E402
from pipeline.provenance import cpu_model  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pipeline.bench", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--goals", type=int, default=10)
    ap.add_argument("--trials", type=int, default=10, help="trials per condition in part 2")
    ap.add_argument("--episodes", type=int, default=3, help="episodes per controller in part 4")
    ap.add_argument("--table1-goals", type=int, default=5, help="goals per column in part 5")
    ap.add_argument("--parts", default="1,2,3,4,5,6", help="comma-separated parts to run, e.g. 2,3")
    args = ap.parse_args(argv)
    parts = {int(p) for p in args.parts.split(",")}
    print(f"# Benchmarks on {cpu_model()}, {os.cpu_count()} cores, one thread per solve")
    if 1 in parts:
        solves.run(args.goals)
    with tempfile.TemporaryDirectory() as tmp:
        if 2 in parts:
            overhead.run_pipeline(args.trials, Path(tmp) / "pipeline")
        if 3 in parts:
            overhead.run_cached(Path(tmp) / "cached")
    if 4 in parts:
        mpc.run(args.episodes)
    if 5 in parts:
        table1.run(args.table1_goals)
    if 6 in parts:
        hardware.run()
    return 0


if __name__ == "__main__":
    sys.exit(main())
