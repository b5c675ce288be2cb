"""Runs an experiment: build the run matrix, skip cached trials, execute, store, consolidate."""
from __future__ import annotations

import io
import json
import sys
from dataclasses import dataclass, field
from pathlib import Path

from pipeline.config import Condition, Experiment
from pipeline.data_files import data_file_hashes
from pipeline.executor import run_dask, run_local
from pipeline.progress import Progress
from pipeline.store import Store, trial_key
from pipeline.trial import TrialSpec, clear_stale_scratch
from solvers.registry import unavailable_reason

SKIPPED_FILE = "skipped.json"


class UnavailableSolvers(RuntimeError):
    """Some conditions need solvers that cannot run here; nothing was run."""


class Interrupted(RuntimeError):
    """Ctrl-C stopped the run; every finished row is stored (`summary`), the table rebuilt."""

    def __init__(self, summary: "RunSummary"):
        self.summary = summary
        super().__init__(f"interrupted: {summary.computed} trials stored")


@dataclass
class RunSummary:
    out_dir: Path
    total: int
    cached: int
    computed: int
    failed: int
    skipped: dict[str, str] = field(default_factory=dict)
    damaged: list[Path] = field(default_factory=list)  # unreadable rows moved aside, recomputed
    unfinished_logs: list[Path] = field(default_factory=list)  # MCAP logs of killed trials


def unavailable_conditions(conditions: list[Condition]) -> dict[str, str]:
    """Condition name -> why its solver (or initial solver) cannot run here."""
    out = {}
    for c in conditions:
        for key, solver in c.solver_configs().items():
            reason = unavailable_reason(solver.name)
            if reason and c.name not in out:
                out[c.name] = f"{key} {solver.name!r}: {reason}"
    return out


def trial_indices(exp: Experiment, trials: int | None, trial: int | None) -> list[int]:
    if trial is not None:
        return [trial]
    return list(range(trials if trials is not None else exp.trials))


def build_specs(exp: Experiment, conditions: list[Condition], indices: list[int],
                out_dir: Path) -> list[TrialSpec]:
    specs = []
    for c in conditions:
        cdict = c.model_dump(mode="json")
        files = data_file_hashes(c)  # a changed data file changes the key as code does
        for i in (i for i in indices if i < c.trial_count(exp.trials)):
            params = {"experiment": exp.name, "condition": cdict, "trial": i, "seed": exp.seed,
                      "time_limit_s": exp.time_limit_s, "data_files": files}
            specs.append(TrialSpec(experiment=exp.name, condition_name=c.name, condition=cdict,
                                   trial=i, seed=exp.seed, time_limit_s=exp.time_limit_s,
                                   key=trial_key(params), out_dir=str(out_dir),
                                   compute_bound=c.task_kind.compute_bound))
    return specs


def effective_workers(conditions: list[Condition], workers: int) -> int:
    """`workers`, or 1 if any condition's task kind runs one trial at a time (a rig)."""
    return 1 if any(c.task_kind.one_at_a_time for c in conditions) else workers


def prepare(conditions: list[Condition], todo: list[TrialSpec]) -> None:
    """Each task kind's preparation of the conditions that have trials to run."""
    names = {s.condition_name for s in todo}
    for c in conditions:
        if c.name in names and c.task_kind.prepare is not None:
            c.task_kind.prepare(c)


def run_experiment(exp: Experiment, out_dir: Path, *, only: str | None = None,
                   trials: int | None = None, trial: int | None = None, workers: int = 1,
                   executor: str = "local", address: str | None = None, force: bool = False,
                   skip_unavailable: bool = False, quiet: bool = False) -> RunSummary:
    conditions = exp.select(only)
    if not conditions:
        raise ValueError(f"no condition matches {only!r}; conditions: "
                         f"{', '.join(c.name for c in exp.conditions)}")
    indices = trial_indices(exp, trials, trial)
    if not indices:
        raise ValueError(f"no trials selected (trials={trials!r}, trial={trial!r})")
    skipped = unavailable_conditions(conditions)
    if skipped and not skip_unavailable:
        lines = "\n".join(f"  {k}: {v}" for k, v in skipped.items())
        raise UnavailableSolvers(f"conditions need solvers unavailable here:\n{lines}\n"
                                 "nothing was run; pass --skip-unavailable to run the rest")
    conditions = [c for c in conditions if c.name not in skipped]
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / SKIPPED_FILE).write_text(json.dumps(skipped, indent=2))
    unfinished = clear_stale_scratch(out_dir)
    store = Store(out_dir)
    specs = build_specs(exp, conditions, indices, out_dir)
    # the full matrix's rows are consolidated below: set aside every unreadable one first
    full = build_specs(exp, [c for c in exp.conditions if c.name not in skipped],
                       trial_indices(exp, None, None), out_dir)
    keys = list(dict.fromkeys([s.key for s in full] + [s.key for s in specs]))
    damaged = store.set_aside_damaged(keys)
    fresh = {c.name for c in conditions
             if c.task_kind.cacheable is not None and not c.task_kind.cacheable(c)}
    todo = [s for s in specs if force or s.condition_name in fresh or not store.reusable(s.key)]
    progress = Progress(exp.name, len(specs), len(specs) - len(todo),
                        stream=io.StringIO() if quiet else sys.stderr)
    failed = stored = 0
    try:
        if todo:
            prepare(conditions, todo)
            workers = effective_workers(conditions, workers)
            rows = run_local(todo, workers) if executor == "local" else \
                run_dask(todo, workers, address)
            for row in rows:
                store.put(row["key"], row)
                stored += 1
                failed += 0 if row["success"] else 1
                progress.update(bool(row["success"]))
    except KeyboardInterrupt:
        store.consolidate(keys)
        raise Interrupted(RunSummary(out_dir, len(specs), len(specs) - len(todo), stored,
                                     failed, skipped, damaged)) from None
    progress.close()
    # the table holds every stored trial of the YAML's full matrix, plus this run's extras
    store.consolidate(keys)
    return RunSummary(out_dir, len(specs), len(specs) - len(todo), len(todo), failed, skipped,
                      damaged, unfinished)
