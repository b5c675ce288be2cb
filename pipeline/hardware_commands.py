"""The hardware task kind's own commands, run on an experiment's conditions:

    python -m pipeline dry-run EXPERIMENT.yaml [--seconds 5] [--rig sim|dds]
    python -m pipeline replay EXPERIMENT.yaml CONDITION TRIAL.mcap

`dry-run` connects to the experiment's rig (starting the simulated one, as a trial would),
sends only zero commands and prints what a trial will see (hardware.dry_run); `replay` runs a
condition's stage offline on a trial's MCAP log and compares its commands with the logged ones
(hardware.replay).
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from hardware.clock import RigClock
from hardware.dry_run import ArrivalLog, dry_run
from hardware.replay import replay
from hardware.rig import rig_for
from pipeline.config import load_experiment
from pipeline.tasks.hw_stage import make_stage, start_pose


def dry_run_main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog="python -m pipeline dry-run",
                                 description="a dry run against the experiment's rig")
    ap.add_argument("experiment", type=Path)
    ap.add_argument("--seconds", type=float, default=5.0, help="how long to listen (rig s)")
    ap.add_argument("--rig", choices=["sim", "dds"])
    args = ap.parse_args(argv)
    exp = load_experiment(args.experiment, {"rig": {"kind": args.rig}} if args.rig else None)
    task = exp.conditions[0].task
    clock = RigClock(task.rig.time_scale)
    rig = rig_for(task.rig, clock, start_pose(task), args.seconds + 10.0)
    rig.start()
    try:
        figures = dry_run(rig.link(clock, ArrivalLog()), clock, args.seconds,
                          task.stage.period_s)
    finally:
        rig.stop(None)
    for topic, f in figures.items():
        print(f"{topic}: " + ", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}"
                                       for k, v in f.items()))
    return 0


def replay_main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog="python -m pipeline replay",
                                 description="a condition's stage replayed on a trial's log")
    ap.add_argument("experiment", type=Path)
    ap.add_argument("condition")
    ap.add_argument("log", type=Path)
    args = ap.parse_args(argv)
    cond = load_experiment(args.experiment).condition(args.condition)
    steps = replay(args.log, lambda link, clock: make_stage(cond, link, clock, limit_solves=False),
                   cond.task.rig.time_scale)
    limited = next((k for k, s in enumerate(steps) if s["time_limited"]), len(steps))
    diff = [float(np.max(np.abs(s["logged"] - s["replayed"]))) for s in steps[:limited]]
    print(f"{len(steps)} commands; compared up to the first time-limited solve: {limited}; "
          f"largest difference {max(diff, default=0.0):.3g} m/s")
    iterations = np.array([s["iterations"] for s in steps if s["iterations"] is not None])
    if iterations.size:  # what each step's solve needs on the trial's own measurements
        print(f"{iterations.size} solves, unlimited: iterations a step median "
              f"{np.median(iterations):.0f}, p90 {np.percentile(iterations, 90):.0f}, max "
              f"{iterations.max()}; per step: {' '.join(str(int(i)) for i in iterations)}")
    return 0

