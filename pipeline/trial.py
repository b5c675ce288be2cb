"""One trial, end to end: sample, dispatch to the task (formulation + solver), record, row.

This runs inside a sandbox process (pipeline.sandbox); the row it returns is stored by the
parent. Columns every row has: experiment, condition, trial, seed, key, formulation, solver,
every condition parameter (dotted names), the sample, status, success, failure_reason,
wall_time_s, solver_time_s, iterations, objective, constraint_violation, the task's own
metrics, provenance (git commit, versions, CPU, date, executor, worker) and the sha256 of
each file the row names (`files_sha256`: its trajectories, recording and attachments).
"""
from __future__ import annotations

import contextlib
import hashlib
import json
import os
import platform
import shutil
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pipeline.config import Condition
from pipeline.provenance import run_provenance, utc_now
from pipeline.recording import Verdict
from pipeline.sampling import trial_rng
from solvers.registry import start_trial

STANDARD_COLUMNS = ("status", "success", "failure_reason", "wall_time_s", "solver_time_s",
                    "iterations", "objective", "constraint_violation")


@dataclass(frozen=True)
class TrialSpec:
    """Everything a sandbox needs to run one trial; `condition` is the condition as a dict."""

    experiment: str
    condition_name: str
    condition: dict
    trial: int
    seed: int
    time_limit_s: float
    key: str
    out_dir: str
    compute_bound: bool = False   # its task kind's: a starved failure is the machine's


def flatten(d: dict, prefix: str = "") -> dict:
    """{'a': {'b': 1}} -> {'a.b': 1}; lists and dicts at the leaves become text."""
    out = {}
    for k, v in d.items():
        name = f"{prefix}{k}"
        if isinstance(v, dict) and v:
            out.update(flatten(v, name + "."))
        else:
            out[name] = v if isinstance(v, (int, float, str, bool)) or v is None else repr(v)
    return out


def recording_path(spec: TrialSpec) -> Path:
    return Path(spec.out_dir) / f"{spec.condition_name}__trial{spec.trial:04d}.rrd"


def trajectory_path(spec: TrialSpec) -> Path:
    return Path(spec.out_dir) / "trajectories" / f"{spec.condition_name}__trial{spec.trial:04d}.npz"


FILE_COLUMNS = ("trajectory_file", "recording")  # and every attachment_* column


def trial_files(row: dict) -> list[str]:
    """The files a row names, relative to its experiment's folder."""
    return [row[c] for c in row if (c in FILE_COLUMNS or c.startswith("attachment_"))
            and isinstance(row[c], str) and row[c]]


def file_intact(folder: Path, row: dict, name: str) -> bool:
    """Whether the file `name` the row names is in `folder` with the sha256 the row recorded
    (`files_sha256`; a row that recorded none has no intact file)."""
    text = row.get("files_sha256")
    digest = json.loads(text).get(name) if isinstance(text, str) else None
    return digest is not None and (folder / name).is_file() and \
        file_sha256(folder / name) == digest


def file_sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def base_row(spec: TrialSpec, cond: Condition, executor: str, worker: str) -> tuple[dict, dict]:
    """The columns known before the trial runs (identity, parameters, sample, provenance),
    and the trial's sample."""
    sample = cond.task_kind.sample(cond.task, trial_rng(spec.seed, spec.trial))
    params = {k: v for k, v in flatten(spec.condition).items() if k != "name"}
    return {"experiment": spec.experiment, "condition": spec.condition_name,
            "trial": spec.trial, "seed": spec.seed, "key": spec.key,
            "formulation": cond.formulation_kind.label(cond.formulation),
            "solver": cond.solver.name if cond.solver else "none",
            "time_limit_s": spec.time_limit_s, **params, **sample,
            "executor": executor, "worker": worker, "date": utc_now(), **run_provenance()}, sample


def failed_row(spec: TrialSpec, executor: str, worker: str, status: str, reason: str,
               wall_time_s: float, log: str) -> dict:
    """A row for a trial that raised, crashed or ran past its time limit."""
    row, _ = base_row(spec, Condition.model_validate(spec.condition), executor, worker)
    row.update({"status": status, "success": False, "failure_reason": reason,
                "wall_time_s": wall_time_s, "solver_time_s": float("nan"), "iterations": -1,
                "objective": float("nan"), "constraint_violation": float("nan"),
                "solver_log": log})
    return row


def run_trial(spec: TrialSpec, executor: str) -> dict:
    """Run one trial in this process and return its row (exceptions propagate)."""
    worker = f"{platform.node()}:{os.getpid()}"
    cond = Condition.model_validate(spec.condition)
    row, sample = base_row(spec, cond, executor, worker)
    start_trial()  # the result must not depend on the trials this process ran before
    t0 = time.perf_counter()
    with scratch_folder(spec):
        outcome = cond.task_kind.run(cond, sample, 0.9 * spec.time_limit_s)
        row["wall_time_s"] = time.perf_counter() - t0
        row.update(outcome.metrics)
        row["solver_log"] = ""
        _keep_files(spec, cond, outcome, row)
    missing = [c for c in STANDARD_COLUMNS if c not in row]
    if missing:
        raise KeyError(f"task {cond.task.kind!r} returned no {', '.join(missing)}")
    return row


SCRATCH = ".scratch"  # under the experiment's folder: each trial's temporary files


@contextlib.contextmanager
def scratch_folder(spec: TrialSpec):
    """The trial's temporary files (the simulated rig's, the MCAP log as it is written, a
    compiler's) in `<experiment>/.scratch/<pid>-<trial>`, removed when the trial ends; one a
    killed trial leaves is cleared by the next run (`clear_stale_scratch`)."""
    folder = Path(spec.out_dir) / SCRATCH / f"{os.getpid()}-{spec.condition_name}-{spec.trial}"
    folder.mkdir(parents=True, exist_ok=True)
    saved = tempfile.tempdir, os.environ.get("TMPDIR")
    tempfile.tempdir, os.environ["TMPDIR"] = str(folder), str(folder)
    try:
        yield folder
    finally:
        tempfile.tempdir = saved[0]
        if saved[1] is None:
            os.environ.pop("TMPDIR", None)
        else:
            os.environ["TMPDIR"] = saved[1]
        shutil.rmtree(folder, ignore_errors=True)


def clear_stale_scratch(out_dir: Path) -> list[Path]:
    """Remove the scratch folders of trials whose process is gone (killed), keeping any MCAP
    log they hold (a killed hardware trial's, what is wanted after an incident) in
    `logs/unfinished/`; return where those logs went."""
    kept = []
    for folder in sorted((Path(out_dir) / SCRATCH).glob("*-*")):
        pid = folder.name.split("-", 1)[0]
        if pid.isdigit() and Path(f"/proc/{pid}").exists():
            continue
        for log in folder.rglob("*.mcap"):
            dest = Path(out_dir) / "logs" / "unfinished" / f"{folder.name}-{log.name}"
            dest.parent.mkdir(parents=True, exist_ok=True)
            shutil.move(log, dest)
            kept.append(dest)
        shutil.rmtree(folder, ignore_errors=True)
    return kept


def _keep_files(spec: TrialSpec, cond: Condition, outcome, row: dict) -> None:
    """The trial's trajectories, attachments and recording into the experiment's folder, their
    names and sha256 into the row."""
    t1 = time.perf_counter()
    if outcome.trajectories:
        path = trajectory_path(spec)
        path.parent.mkdir(parents=True, exist_ok=True)
        np.savez(path, **outcome.trajectories)
        row["trajectory_file"] = str(path.relative_to(spec.out_dir))
    for suffix, made in outcome.attachments.items():
        kept = recording_path(spec).with_suffix(suffix)
        shutil.move(made, kept)
        kept.chmod(0o644)
        row[f"attachment{suffix.replace('.', '_')}"] = kept.name
    record = cond.task_kind.record
    if cond.task.record and outcome.trajectories and record is not None:
        path = recording_path(spec)
        record(path, f"{spec.experiment}/{spec.condition_name}/{spec.trial}", outcome.trajectories,
               Verdict.of(row, cond.task_kind.metrics, cond.task))
        row["recording"] = path.name
    row["files_sha256"] = json.dumps({name: file_sha256(Path(spec.out_dir) / name)
                                      for name in trial_files(row)})
    row["store_time_s"] = time.perf_counter() - t1
