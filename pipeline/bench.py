"""Benchmarks (`make bench`): speed figures measured side by side in one run, one thread.

1. Per-solve time of every qs_planning condition's formulation and solver (and IPOPT with
   JIT-compiled functions for the best STC form and CC), N = 35, static initial guess, on the
   same goals; IPOPT on the same friction model is the baseline of each ratio.
2. The pipeline's own time per trial (sampling, dispatch, storing, recording; the solver build
   counted apart) against the median trial time, over a real qs_planning run (every
   condition, a few trials each).
3. A fully cached re-run of a 100-trial experiment, as a user runs it (CLI, new process).
4. Closed-loop MPC per control step (fig3_line): every controller of the YAML, plus the declared
   NLP-STC controller without its warm-start options and with JIT, on the same perturbed starts
   of the exact plant; tracking and mode agreement beside the times, since a fast scheme must
   track as well as the converged IPOPT controller. A controller's initial solve (before the
   first command) is timed apart from its control steps, and the controller is also run
   without it. Episodes go round-robin over the controllers.

Targets (issue #2): best reliable STC form at a median <= 10 ms per solve; pipeline time under
10% of the median trial time; cached re-run of 100 trials under 10 s. Issue #3: NLP-STC median
<= 2 ms and p99 <= 10 ms per control step; an open MIQP solver at a median <= 50 ms per step.
Nothing is asserted.
"""
from __future__ import annotations

import argparse
import contextlib
import io
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_v] = "1"

import numpy as np  # noqa: E402

from formulations.pusher_slider.model import SliderParams  # noqa: E402
from formulations.pusher_slider.nlp import PushingLimits, TrackingWeights, build_pushing_nlp  # noqa: E402
from pipeline.config import load_experiment  # noqa: E402
from pipeline.provenance import ROOT, cpu_model  # noqa: E402
from pipeline.runner import run_experiment, unavailable_conditions  # noqa: E402
from pipeline.sampling import trial_rng  # noqa: E402
from pipeline.store import load_table  # noqa: E402
from pipeline.tasks import qs_mpc, qs_planning  # noqa: E402
from solvers.registry import get_solver, unavailable_reason  # noqa: E402

EXPERIMENT = ROOT / "experiments" / "qs_planning.yaml"
MPC_EXPERIMENT = ROOT / "experiments" / "fig3_line.yaml"
QUIET = {"ipopt": {"print_level": 0}, "fatrop": {"print_level": 0},
         "sqp": {"print_iteration": False, "print_header": False, "print_status": False},
         "snopt": {}, "gurobi": {"OutputFlag": 0}, "scip": {}, "daqp": {}}


def quieted(cond):
    """The condition with its solver's console log off (a log printed inside the timed call
    would be timed with it)."""
    return cond.model_copy(update={
        key: cfg.model_copy(update={"options": {**cfg.options, **QUIET[cfg.name]}})
        for key, cfg in cond.solver_configs().items()})


def solve_times(cond, goals: list[dict], jit: bool = False) -> dict:
    """Solve the condition's planning NLP for each goal as the task does (homotopy included)."""
    t = cond.task
    params = SliderParams(**t.slider.model_dump())
    limits = PushingLimits(**t.limits.model_dump())
    weights = TrackingWeights(**t.weights.model_dump())
    settings = quieted(cond).solver.model_copy(update={"jit": jit})
    backend = get_solver(cond.solver.name)
    times, iters, ok = [], [], 0
    for i, g in enumerate(goals):
        goal = np.array([g["goal_x"], g["goal_y"], g["goal_theta"], 0.0])
        ref = np.linspace(np.zeros(4), goal, t.horizon.n + 1).T

        def build(model):
            return build_pushing_nlp(params, limits, weights, model, t.horizon.h, np.zeros(4), ref)
        # SNOPT's print file is echoed to Python's stdout after each solve (for the trial log)
        with contextlib.redirect_stdout(io.StringIO()):
            if i == 0:  # build (and JIT-compile) the solver outside the timing
                qs_planning.solve_plan(build, cond.formulation.friction, backend, settings, 60)
            _, res = qs_planning.solve_plan(build, cond.formulation.friction, backend, settings, 60)
        times.append(res.wall_time_s)
        iters.append(res.iterations)
        ok += bool(res.success)
    a = np.array(times)
    return {"median_ms": 1e3 * np.median(a), "p90_ms": 1e3 * np.percentile(a, 90),
            "max_ms": 1e3 * a.max(), "iters": float(np.median(iters)), "ok": ok, "n": len(goals)}


def bench_solves(n_goals: int) -> None:
    exp = load_experiment(EXPERIMENT)
    goals = [qs_planning.sample(exp.conditions[0].task, trial_rng(exp.seed, i)) for i in range(n_goals)]
    print(f"\n## 1. Per-solve time, N = 35, static guess, {n_goals} goals (wall time of the solve call)\n")
    print("| condition | solver | converged | median ms | p90 ms | max ms | median iters | "
          "median vs IPOPT same friction |")
    print("|---|---|---|---|---|---|---|---|")
    baseline: dict[str, float] = {}
    rows = []
    for cond in exp.conditions:
        if unavailable_reason(cond.solver.name):
            print(f"| {cond.name} | {cond.solver.name} | unavailable: {unavailable_reason(cond.solver.name)} |")
            continue
        friction = repr(cond.formulation.friction)
        r = solve_times(cond, goals)
        if cond.solver.name == "ipopt":
            baseline[friction] = r["median_ms"]
        rows.append((cond.name, cond.solver.name, friction, r))
        if cond.solver.name == "ipopt" and cond.name in ("stc_smooth-ipopt", "cc-ipopt"):
            rows.append((cond.name + "+jit", "ipopt+jit", friction, solve_times(cond, goals, jit=True)))
    for name, solver, friction, r in rows:
        ratio = r["median_ms"] / baseline[friction] if friction in baseline else float("nan")
        print(f"| {name} | {solver} | {r['ok']}/{r['n']} | {r['median_ms']:.1f} | {r['p90_ms']:.1f} | "
              f"{r['max_ms']:.1f} | {r['iters']:.0f} | {ratio:.2f} |")


def _pipeline_run(exp, trials: int, out: Path):
    """(seconds outside the trials, rows) of a one-worker run of `trials` per condition."""
    t0 = time.perf_counter()
    run_experiment(exp, out, trials=trials, workers=1, quiet=True)
    elapsed = time.perf_counter() - t0
    df = load_table(out)
    return elapsed - df.wall_time_s.sum(), df


def bench_pipeline(n_trials: int, out: Path) -> None:
    """Pipeline time per trial as the slope between runs of n/2 and n trials per condition, so
    fixed costs of a run (sandbox start, availability checks, consolidating) are apart."""
    exp = load_experiment(EXPERIMENT)
    half = max(1, n_trials // 2)
    fixed_half, df_half = _pipeline_run(exp, half, out / "half")
    fixed_full, df = _pipeline_run(exp, n_trials, out / "full")
    per_trial = (fixed_full - fixed_half) / (len(df) - len(df_half))
    fixed = fixed_half - per_trial * len(df_half)
    trial = (df.wall_time_s - df.build_time_s.fillna(0.0)).to_numpy()
    smooth = df[df.condition == "stc_smooth-ipopt"]
    smooth_trial = float(np.median(smooth.wall_time_s - smooth.build_time_s))
    print(f"\n## 2. Pipeline time per trial (qs_planning, every one of its "
          f"{df.condition.nunique()} conditions, runs of {half} and {n_trials} trials each, 1 worker)\n")
    print(f"- median trial time (task: solve + rollout, solver builds excluded) "
          f"{1e3 * np.median(trial):.1f} ms")
    print(f"- pipeline time per trial (slope between the two runs: sampling, dispatch, recording, "
          f"storing): {1e3 * per_trial:.1f} ms = {100 * per_trial / np.median(trial):.0f}% of the "
          f"median trial time (target < 10%); of it recording + trajectory file "
          f"{1e3 * df.store_time_s.median():.1f} ms")
    print(f"- fixed cost of a run (sandbox start, solver availability checks, consolidating): "
          f"{fixed:.2f} s")
    print(f"- against the fastest condition alone (stc_smooth-ipopt, median trial "
          f"{1e3 * smooth_trial:.1f} ms): {100 * per_trial / smooth_trial:.0f}%")


def bench_cached_rerun(out_root: Path) -> None:
    cmd = [sys.executable, "-m", "pipeline", "run", str(EXPERIMENT), "--only", "stc_smooth-ipopt",
           "--trials", "100", "--out", str(out_root)]
    subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True)
    t0 = time.perf_counter()
    subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True)
    cached = time.perf_counter() - t0
    print("\n## 3. Fully cached re-run of a 100-trial experiment (CLI, new process, report "
          f"included)\n\n- {cached:.2f} s (target < 10 s)")


def mpc_controllers(exp) -> list:
    """The YAML's controllers; the declared NLP-STC one also without warm-start options and
    with JIT, and the real-time-iteration one also with a single iteration per step and
    without its initial solve, named apart."""
    out = []
    for cond in exp.conditions:
        out.append(cond)
        if cond.name == "nlp_stc":
            quiet = {"print_level": 0}
            out.append(cond.model_copy(update={
                "name": "nlp_stc, no warm-start options",
                "solver": cond.solver.model_copy(update={"options": quiet})}))
            out.append(cond.model_copy(update={
                "name": "nlp_stc + JIT", "solver": cond.solver.model_copy(update={"jit": True})}))
        if cond.solver.real_time_iteration and cond.solver.max_iter > 1:
            out.append(cond.model_copy(update={
                "name": f"{cond.name}, 1 iteration per step",
                "solver": cond.solver.model_copy(update={"max_iter": 1})}))
        if cond.initial_solver:
            out.append(cond.model_copy(update={"name": f"{cond.name}, no initial solve",
                                               "initial_solver": None}))
    return out


def bench_mpc(n_episodes: int) -> None:
    exp = load_experiment(MPC_EXPERIMENT)
    samples = [qs_mpc.sample(exp.conditions[0].task, trial_rng(exp.seed, i))
               for i in range(n_episodes)]
    print(f"\n## 4. MPC per control step ({exp.name}, {n_episodes} episodes each, exact plant, "
          "solver builds excluded)\n")
    print("| controller | solver | failed steps | median ms | p90 ms | p99 ms | max ms | "
          "initial solve ms | mean error mm | mode agreement | median vs target | "
          "median vs nlp_stc |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    controllers = []
    for cond in mpc_controllers(exp):
        reason = unavailable_conditions([cond]).get(cond.name)
        if reason:
            print(f"| {cond.name} | {cond.solver.name} | unavailable: {reason} |")
            continue
        cond = quieted(cond)
        qs_mpc.run(cond, samples[0], 600.0)  # build (and JIT-compile) outside the timing
        controllers.append(cond)
    # episodes round-robin over the controllers, so that every controller meets the VM's
    # slow and fast spells alike (run one after another, medians moved by up to 40%)
    outs = {c.name: [] for c in controllers}
    for sample in samples:
        for cond in controllers:
            outs[cond.name].append(qs_mpc.run(cond, sample, 600.0))
    reference = None
    for cond in controllers:
        runs = outs[cond.name]
        a = 1e3 * np.concatenate([qs_mpc.control_step_times(o.trajectories) for o in runs])
        fails = sum(o.metrics["solve_fail_count"] for o in runs)
        err = np.mean([o.metrics["tracking_error_mean_m"] for o in runs])
        modes = np.mean([o.metrics["mode_agreement"] for o in runs])
        med = float(np.median(a))
        reference = med if cond.name == "nlp_stc" else reference
        target = 50.0 if cond.formulation.kind == "qs_miqp" else 2.0
        first = (f"{1e3 * np.median([o.metrics['init_solve_time_s'] for o in runs]):.1f}"
                 if cond.initial_solver else "-")
        print(f"| {cond.name} | {cond.solver.name} | {fails}/{a.size} | {med:.1f} | "
              f"{np.percentile(a, 90):.1f} | {np.percentile(a, 99):.1f} | {a.max():.1f} | "
              f"{first} | {1e3 * err:.1f} | {modes:.2f} | {med / target:.1f}x "
              f"({target:g} ms) | {med / reference:.2f} |")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pipeline.bench", description=__doc__)
    ap.add_argument("--goals", type=int, default=10)
    ap.add_argument("--trials", type=int, default=10, help="trials per condition in part 2")
    ap.add_argument("--episodes", type=int, default=3, help="episodes per controller in part 4")
    ap.add_argument("--parts", default="1,2,3,4", help="comma-separated parts to run, e.g. 2,3")
    args = ap.parse_args(argv)
    parts = {int(p) for p in args.parts.split(",")}
    print(f"# Benchmarks on {cpu_model()}, {os.cpu_count()} cores, one thread per solve")
    if 1 in parts:
        bench_solves(args.goals)
    with tempfile.TemporaryDirectory() as tmp:
        if 2 in parts:
            bench_pipeline(args.trials, Path(tmp) / "pipeline")
        if 3 in parts:
            bench_cached_rerun(Path(tmp) / "cached")
    if 4 in parts:
        bench_mpc(args.episodes)
    return 0


if __name__ == "__main__":
    sys.exit(main())
