"""Part 4: closed-loop MPC per control step (fig3_line): every controller of the YAML and its
declared variants, on the same perturbed starts of the exact plant; tracking and mode
agreement beside the times, since a fast scheme must track as well as the converged IPOPT
controller. A controller's initial solve (before the first command) is timed apart from its
control steps. Episodes go round-robin over the controllers."""
from __future__ import annotations

import numpy as np

from pipeline.bench.variants import quieted, with_variants
from pipeline.runner import unavailable_conditions
from pipeline.sampling import trial_rng
from pipeline.tasks import qs_mpc
from pipeline.tasks.pushing.tracking import control_step_times

TARGET_MS = {"nlp": 2.0, "miqp": 50.0}  # median per control step, the target


def run(n_episodes: int) -> None:
    exp, conditions = with_variants("fig3_line.yaml")
    samples = [qs_mpc.sample(exp.conditions[0].task, trial_rng(exp.seed, i))
               for i in range(n_episodes)]
    baseline = exp.conditions[0].name
    print(f"\n## 4. MPC per control step ({exp.name}, {n_episodes} episodes each, exact plant, "
          "solver builds excluded)\n")
    print("| controller | solver | failed steps | median ms | p90 ms | p99 ms | max ms | "
          f"initial solve ms | mean error mm | mode agreement | median vs target | "
          f"median vs {baseline} |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    controllers = []
    for cond in conditions:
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
    medians = {}
    for cond in controllers:
        runs = outs[cond.name]
        a = 1e3 * np.concatenate([control_step_times(o.trajectories) for o in runs])
        medians[cond.name] = med = float(np.median(a))
        fails = sum(o.metrics["solve_fail_count"] for o in runs)
        err = np.mean([o.metrics["tracking_error_mean_m"] for o in runs])
        modes = np.mean([o.metrics["mode_agreement"] for o in runs])
        target = TARGET_MS[cond.formulation_kind.problem_kind]
        first = (f"{1e3 * np.median([o.metrics['init_solve_time_s'] for o in runs]):.1f}"
                 if cond.initial_solver else "-")
        ratio = med / medians[baseline] if baseline in medians else float("nan")
        print(f"| {cond.name} | {cond.solver.name} | {fails}/{a.size} | {med:.1f} | "
              f"{np.percentile(a, 90):.1f} | {np.percentile(a, 99):.1f} | {a.max():.1f} | "
              f"{first} | {1e3 * err:.1f} | {modes:.2f} | {med / target:.1f}x "
              f"({target:g} ms) | {ratio:.2f} |")
