"""Part 1: per-solve time of every qs_planning condition (and its declared variants) on the
same goals, N = 35, static initial guess; IPOPT on the same friction model is the baseline
of each ratio. The problems are the task's own (pipeline.tasks.qs_planning.planning_problem),
homotopy included."""
from __future__ import annotations

import contextlib
import io

import numpy as np

from pipeline.bench.variants import quieted, with_variants
from pipeline.sampling import trial_rng
from pipeline.tasks import qs_planning
from solvers.registry import get_solver, unavailable_reason


def solve_times(cond, samples: list[dict]) -> dict:
    """Median, p90 and max wall time (ms) of the condition's solves of the samples' problems,
    the solver built (and JIT-compiled) outside the timing."""
    cond = quieted(cond)
    backend = get_solver(cond.solver.name)
    times, iters, ok = [], [], 0
    for i, sample in enumerate(samples):
        build, _, _ = qs_planning.planning_problem(cond, sample)
        # SNOPT's print file is echoed to Python's stdout after each solve (for the trial log)
        with contextlib.redirect_stdout(io.StringIO()):
            if i == 0:
                qs_planning.solve_plan(build, cond.formulation.friction, backend, cond.solver, 60)
            _, res = qs_planning.solve_plan(build, cond.formulation.friction, backend,
                                            cond.solver, 60)
        times.append(res.wall_time_s)
        iters.append(res.iterations)
        ok += bool(res.success)
    a = 1e3 * np.array(times)
    return {"median_ms": np.median(a), "p90_ms": np.percentile(a, 90), "max_ms": a.max(),
            "iters": float(np.median(iters)), "ok": ok, "n": len(samples)}


def run(n_goals: int) -> None:
    exp, conditions = with_variants("qs_planning.yaml")
    samples = [qs_planning.sample(exp.conditions[0].task, trial_rng(exp.seed, i))
               for i in range(n_goals)]
    print(f"\n## 1. Per-solve time, N = 35, static guess, {n_goals} goals (wall time of the "
          "solve call)\n")
    print("| condition | solver | converged | median ms | p90 ms | max ms | median iters | "
          "median vs IPOPT same friction |")
    print("|---|---|---|---|---|---|---|---|")
    baseline: dict[str, float] = {}
    rows = []
    for cond in conditions:
        reason = unavailable_reason(cond.solver.name)
        if reason:
            print(f"| {cond.name} | {cond.solver.name} | unavailable: {reason} |")
            continue
        r = solve_times(cond, samples)
        friction = repr(cond.formulation.friction)
        if cond.solver.name == "ipopt" and not cond.solver.jit:
            baseline.setdefault(friction, r["median_ms"])
        rows.append((cond, friction, r))
    for cond, friction, r in rows:
        ratio = r["median_ms"] / baseline[friction] if friction in baseline else float("nan")
        solver = cond.solver.name + ("+jit" if cond.solver.jit else "")
        print(f"| {cond.name} | {solver} | {r['ok']}/{r['n']} | {r['median_ms']:.1f} | "
              f"{r['p90_ms']:.1f} | {r['max_ms']:.1f} | {r['iters']:.0f} | {ratio:.2f} |")
