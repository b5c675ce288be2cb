"""Part 5: every Table 1 column on the same goals in one run (goals round-robin over the
columns), with the ratios of average solve time over converged runs, STC / CC and CA / no CA
per solver, beside the paper's (IPOPT 0.78 and 0.27). Targets on this machine:
every STC column with IPOPT at >= 99% success and <= 0.5 s average over converged runs; the
SNOPT STC columns >= 95% at <= 1 s."""
from __future__ import annotations

import contextlib
import io

import numpy as np

from pipeline.config import load_experiment
from pipeline.sampling import trial_rng
from pipeline.tasks import arm_pushing
from solvers.registry import unavailable_reason

RATIOS = (("ipopt_with_ca", "ipopt_without_ca"), ("snopt_with_ca", "snopt_without_ca"),
          ("ipopt_stc", "ipopt_cc"), ("snopt_stc", "snopt_cc"))
YAMLS = ("table1_contact_activation.yaml", "table1_friction.yaml")
"""The Table 1 experiments; their columns are the conditions with a `report.paper` entry (the
paper's figures, copied into the YAML once)."""


def run(n_goals: int) -> None:
    print(f"\n## 5. Table 1's columns, {n_goals} goals each, side by side (solver time; the "
          "MuJoCo replay not timed)\n")
    stats: dict[str, dict] = {}
    paper: dict[str, float] = {}
    for name in YAMLS:
        exp = load_experiment(f"experiments/{name}")
        paper.update({c: v["time_avg_s"] for c, v in exp.report.paper.items()})
        conds = [c for c in exp.conditions if c.name in exp.report.paper
                 and not unavailable_reason(c.solver.name)]
        rows: dict[str, list] = {c.name: [] for c in conds}
        for i in range(n_goals):
            for cond in conds:
                sample = arm_pushing.sample(cond.task, trial_rng(exp.seed, i))
                with contextlib.redirect_stdout(io.StringIO()):  # SNOPT's print file
                    m = arm_pushing.run(cond, sample, exp.time_limit_s).metrics
                rows[cond.name].append((m["success"], m["solver_success"], m["solver_time_s"]))
        for cname, r in rows.items():
            ok, conv, t = (np.array(x) for x in zip(*r))
            stats[cname] = {"success": ok.mean(), "converged": conv.mean(),
                            "avg": t[conv.astype(bool)].mean() if conv.any() else np.nan,
                            "median": np.median(t)}
    print("| column | success | converged | avg s (converged) | median s (all) | paper avg s |")
    print("|---|---|---|---|---|---|")
    for cname, s in stats.items():
        print(f"| {cname} | {s['success']:.2f} | {s['converged']:.2f} | {s['avg']:.2f} | "
              f"{s['median']:.2f} | {paper[cname]:.2f} |")
    print("\n| ratio (avg over converged) | ours | paper |\n|---|---|---|")
    for a, b in RATIOS:
        if a in stats and b in stats:
            print(f"| {a} / {b} | {stats[a]['avg'] / stats[b]['avg']:.2f} | "
                  f"{paper[a] / paper[b]:.2f} |")
