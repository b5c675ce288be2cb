"""Probe task: exercises the executor's handling of trials that raise, crash or hang.

It solves nothing; its rows carry the same columns as any task, so tests and users can check
that failures become rows and the run goes on.
"""
from __future__ import annotations

import os
import signal
import time

from pipeline.tasks.outcome import TrialOutcome


def sample(task, rng) -> dict:
    return {"value": float(rng.uniform())}


def run(condition, sample: dict, time_limit_s: float) -> TrialOutcome:
    f = condition.formulation
    time.sleep(f.sleep_s)
    if f.behaviour == "raise":
        raise RuntimeError("probe raised on purpose")
    if f.behaviour == "crash":
        os.kill(os.getpid(), signal.SIGSEGV)
    if f.behaviour == "hang":
        while True:
            time.sleep(1.0)
    return TrialOutcome(metrics={"success": True, "failure_reason": "", "status": "ok",
                                 "solver_time_s": 0.0, "iterations": 0, "objective": 0.0,
                                 "constraint_violation": 0.0, "value": sample["value"]})
