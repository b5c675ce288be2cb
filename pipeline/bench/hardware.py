"""Part 6: the hardware stage against the simulated rig, in real time: every condition of
hw_line.yaml (the paper's controller by IPOPT, the real-time iterations at two and at one SQP
iteration a step, the tracking variant) one trial each, one after the other in this run, with
per-step compute time (mean, p99), the deadline-miss rate and the tracking error, and each
scheme's mean step time over IPOPT's. Targets: real-time iterations at <= 0.25x
IPOPT's per-step time, p99 under the control period, misses under 0.1% at 30 Hz with the
machine otherwise idle."""
from __future__ import annotations

import contextlib
import io

from pipeline.config import load_experiment
from pipeline.tasks import hw_pushing

YAML = "experiments/hw_line.yaml"
BASELINE = "nlp_stc"


def run() -> None:
    exp = load_experiment(YAML)
    period = exp.conditions[0].task.stage.period_s
    print(f"\n## 6. The hardware stage against the simulated rig ({YAML}, real time, control "
          f"period {1e3 * period:.1f} ms), one trial per condition\n")
    rows = {}
    for cond in exp.conditions:
        with contextlib.redirect_stdout(io.StringIO()):
            outcome = hw_pushing.run(cond, {}, exp.time_limit_s)
        for path in outcome.attachments.values():
            path.unlink(missing_ok=True)
        rows[cond.name] = outcome.metrics
    print("| condition | steps | mean ms | p99 ms | misses | miss rate | tracking mm | stop "
          f"| mean / {BASELINE}'s |")
    print("|---|---|---|---|---|---|---|---|---|")
    base = rows[BASELINE]["compute_time_mean_s"]
    for name, m in rows.items():
        steps = max(int(m["control_steps"]), 1)
        print(f"| {name} | {m['control_steps']} | {1e3 * m['compute_time_mean_s']:.1f} | "
              f"{1e3 * m['compute_time_p99_s']:.1f} | {m['deadline_misses']} | "
              f"{m['deadline_misses'] / steps:.2%} | {1e3 * m['tracking_error_mean_m']:.1f} | "
              f"{m['stops'] or '-'} | {m['compute_time_mean_s'] / base:.2f} |")
