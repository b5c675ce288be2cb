"""Part 2: the pipeline's own time per trial (sampling, dispatch, storing, recording; solver
builds counted apart) against the median trial time, over real qs_planning runs of every
condition. Part 3: a fully cached re-run of a 100-trial experiment, as a user runs it (CLI,
new process, report included)."""
from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from pipeline.bench.variants import EXPERIMENTS
from pipeline.config import load_experiment
from pipeline.provenance import ROOT
from pipeline.runner import run_experiment
from pipeline.store import load_table

PLANNING = EXPERIMENTS / "qs_planning.yaml"


def _pipeline_run(exp, trials: int, out: Path):
    """(seconds outside the trials, rows) of a one-worker run of `trials` per condition."""
    t0 = time.perf_counter()
    run_experiment(exp, out, trials=trials, workers=1, quiet=True)
    elapsed = time.perf_counter() - t0
    df = load_table(out)
    return elapsed - df.wall_time_s.sum(), df


def run_pipeline(n_trials: int, out: Path) -> None:
    """Pipeline time per trial as the slope between runs of n/2 and n trials per condition, so
    fixed costs of a run (sandbox start, availability checks, consolidating) are apart."""
    exp = load_experiment(PLANNING)
    half = max(1, n_trials // 2)
    fixed_half, df_half = _pipeline_run(exp, half, out / "half")
    fixed_full, df = _pipeline_run(exp, n_trials, out / "full")
    per_trial = (fixed_full - fixed_half) / (len(df) - len(df_half))
    fixed = fixed_half - per_trial * len(df_half)
    df = df.assign(task_s=df.wall_time_s - df.build_time_s.fillna(0.0))
    trial = df.task_s.to_numpy()
    solved = df[df.success.astype(bool)]
    fastest = solved.groupby("condition").task_s.median().sort_values()
    print(f"\n## 2. Pipeline time per trial (qs_planning, every one of its "
          f"{df.condition.nunique()} conditions, runs of {half} and {n_trials} trials each, "
          "1 worker)\n")
    print(f"- median trial time (task: solve + rollout, solver builds excluded) "
          f"{1e3 * np.median(trial):.1f} ms")
    print(f"- pipeline time per trial (slope between the two runs: sampling, dispatch, "
          f"recording, storing): {1e3 * per_trial:.1f} ms = "
          f"{100 * per_trial / np.median(trial):.0f}% of the median trial time (target < 10%); "
          f"of it recording + trajectory file {1e3 * df.store_time_s.median():.1f} ms")
    print(f"- fixed cost of a run (sandbox start, solver availability checks, consolidating): "
          f"{fixed:.2f} s")
    print(f"- against the fastest condition alone ({fastest.index[0]}, median successful trial "
          f"{1e3 * fastest.iloc[0]:.1f} ms): {100 * per_trial / fastest.iloc[0]:.0f}%")


def run_cached(out_root: Path) -> None:
    exp = load_experiment(PLANNING)
    first = exp.conditions[0].name
    cmd = [sys.executable, "-m", "pipeline", "run", str(PLANNING), "--only", first,
           "--trials", "100", "--out", str(out_root)]
    subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True)
    t0 = time.perf_counter()
    subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True)
    cached = time.perf_counter() - t0
    print(f"\n## 3. Fully cached re-run of a 100-trial experiment ({first}; CLI, new process, "
          f"report included)\n\n- {cached:.2f} s (target < 10 s)")
