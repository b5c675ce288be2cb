"""Probe task: exercises the executor's handling of trials that raise, crash or hang.

It solves nothing; its rows carry the same columns as any task, so tests and users can check
that failures become rows and the run goes on. It brings its own formulation kind, `probe`,
which says how the trial behaves.
"""
from __future__ import annotations

import os
import signal
import subprocess
import time
from typing import Literal

import numpy as np
from pydantic import Field

from formulations.registry import FORMULATIONS, FormulationKind
from common.schema import Strict
from pipeline.tasks.outcome import TrialOutcome
from pipeline.tasks.registry import TASKS, TaskKind


class ProbeTask(Strict):
    """Exercises the executor (raise, crash, hang, killed from outside, fail) without solving
    anything."""

    kind: Literal["probe"]
    record: bool = False


class ProbeFormulation(Strict):
    """No optimisation: how the probe trial behaves, after sleeping `sleep_s` seconds."""

    kind: Literal["probe"]
    behaviour: Literal["ok", "raise", "crash", "hang", "killed", "fail"] = "ok"
    sleep_s: float = Field(0.0, ge=0)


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
    if f.behaviour == "killed":  # as the OOM killer or a user would, from outside the trial
        subprocess.run(["kill", "-KILL", str(os.getpid())], check=False)
        time.sleep(5.0)
    if f.behaviour == "fail":  # a failed result, after `sleep_s` off the CPU
        return TrialOutcome(metrics={"success": False, "failure_reason": "probe failed",
                                     "status": "failed", "solver_time_s": 0.0, "iterations": 0,
                                     "objective": 0.0, "constraint_violation": 0.0,
                                     "value": sample["value"]})
    return TrialOutcome(metrics={"success": True, "failure_reason": "", "status": "ok",
                                 "solver_time_s": 0.0, "iterations": 0, "objective": 0.0,
                                 "constraint_violation": 0.0, "value": sample["value"]},
                        trajectories={"value": np.array([sample["value"]])})


FORMULATIONS.register(FormulationKind(name="probe", config=ProbeFormulation, problem_kind="none"))
TASKS.register(TaskKind(name="probe", config=ProbeTask, formulations=frozenset({"probe"}),
                        sample=sample, run=run, metrics=("value",)))
