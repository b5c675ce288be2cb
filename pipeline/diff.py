"""Compare a fresh run with the shipped reference results trial by trial.

Rows are paired by (condition, trial). Compared: `status`, `success`, `iterations` and every
other text, flag or integer column exactly (parameters, the sample, failure reasons);
floating-point columns (objective, constraint violation, every task metric, the sample) to a
relative tolerance (1e-6 by default; two NaNs agree). A reference cell that is empty where the
fresh one has a value (the reference row predates the column) is not compared and counted.
Not compared: times (columns holding `time` and ending in `_s`, apart from `time_limit_s`, and
the deadlines met, `CLOCKED`), provenance and bookkeeping (key, git commit, versions, CPU,
host, date, executor, worker, logs, file names). Trials cut by a
wall-clock limit on either side (a sandbox timeout, a solver's time limit) and the rows that
`results/reference/IRREPRODUCIBLE.yaml` lists are left out and listed apart.
"""
from __future__ import annotations

import fnmatch
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from pipeline.statuses import RETRIED, cut_by_wall_clock
from pipeline.store import load_table

EXACT = ("status", "success", "iterations")
PROVENANCE = frozenset({"key", "date", "executor", "worker", "git_commit", "cpu_model", "python",
                        "hostname", "code_hash", "solver_log", "trajectory_file", "recording",
                        "files_sha256", "cpu_share"})
IRREPRODUCIBLE = "IRREPRODUCIBLE.yaml"
CLOCKED = frozenset({"closed_loop_replans_in_budget", "deadline_misses", "missed_boundaries"})


def is_time_column(name: str) -> bool:
    """Columns that hold a measured duration (s), or a count or share of deadlines met
    (`CLOCKED`), which no two runs share."""
    return name in CLOCKED or ("time" in name and name.endswith("_s") and name != "time_limit_s")


def not_compared(name: str) -> bool:
    return name in PROVENANCE or name.startswith("version_") or is_time_column(name)


def _is_null(v) -> bool:
    try:
        return bool(pd.isna(v))
    except (TypeError, ValueError):  # arrays and other containers are values
        return False


def values_differ(a, b, rtol: float) -> bool:
    """Whether two cells differ: floating-point numbers beyond `rtol` (relative), anything else
    (text, flags, integers) exactly; a flag never equals a number."""
    na, nb = _is_null(a), _is_null(b)
    if na or nb:
        return na != nb
    flags = (bool, np.bool_)
    if isinstance(a, flags) or isinstance(b, flags):
        return not (isinstance(a, flags) and isinstance(b, flags) and bool(a) == bool(b))
    numbers = (int, float, np.integer, np.floating)
    if isinstance(a, (float, np.floating)) or isinstance(b, (float, np.floating)):
        if not (isinstance(a, numbers) and isinstance(b, numbers)):
            return True
        return not math.isclose(float(a), float(b), rel_tol=rtol, abs_tol=0.0)
    return a != b


def known_irreproducible(reference_root: Path, experiment: str) -> dict[tuple[str, int], str]:
    """(condition, trial) -> why, for the rows the reference folder's list names; a condition
    may be a shell-style pattern (`nlp_*`, `*`)."""
    path = Path(reference_root) / IRREPRODUCIBLE
    if not path.exists():
        return {}
    entries = (yaml.safe_load(path.read_text()) or {}).get(experiment, []) or []
    out = {}
    for e in entries:
        for t in e["trials"]:
            out[(e["condition"], int(t))] = e["reason"]
    return out


@dataclass
class TrialDiff:
    condition: str
    trial: int
    cells: list[str]  # "column: fresh X, reference Y"


@dataclass
class DiffResult:
    experiment: str
    compared: int = 0
    columns: list[str] = field(default_factory=list)
    differing: list[TrialDiff] = field(default_factory=list)
    missing_fresh: list[tuple[str, int]] = field(default_factory=list)
    not_in_reference: list[tuple[str, int]] = field(default_factory=list)
    wall_clock: list[tuple[str, int, str]] = field(default_factory=list)
    irreproducible: list[tuple[str, int, str]] = field(default_factory=list)
    new_columns: list[str] = field(default_factory=list)
    unrecorded: dict[str, int] = field(default_factory=dict)  # column -> trials without it

    @property
    def ok(self) -> bool:
        return not self.differing and not self.missing_fresh


def _select(df: pd.DataFrame, trials: int | None, only: str | None) -> pd.DataFrame:
    keep = np.ones(len(df), bool)
    if trials is not None:
        keep &= df.trial.to_numpy() < trials
    if only is not None:
        keep &= np.array([fnmatch.fnmatchcase(c, only) for c in df.condition], bool)
    return df[keep]


def _listed(irreproducible: dict[tuple[str, int], str], condition: str, trial: int) -> str | None:
    return next((why for (pattern, t), why in irreproducible.items()
                 if t == trial and fnmatch.fnmatchcase(condition, pattern)), None)


def diff_trials(experiment: str, fresh: pd.DataFrame, reference: pd.DataFrame, *,
                trials: int | None = None, only: str | None = None, rtol: float = 1e-6,
                irreproducible: dict[tuple[str, int], str] | None = None) -> DiffResult:
    """Pair fresh and reference rows by (condition, trial) within the selection and compare
    their deterministic columns."""
    out = DiffResult(experiment)
    irreproducible = irreproducible or {}
    fresh = _select(fresh, trials, only).set_index(["condition", "trial"])
    reference = _select(reference, trials, only).set_index(["condition", "trial"])
    columns = [c for c in reference.columns if not not_compared(c)]
    out.columns = columns
    out.new_columns = sorted(c for c in fresh.columns if c not in reference.columns
                             and not not_compared(c))
    out.not_in_reference = sorted(i for i in fresh.index if i not in reference.index)
    for idx, ref in reference.iterrows():
        if idx not in fresh.index or fresh.loc[idx].get("status") in RETRIED:
            out.missing_fresh.append(idx)  # a retried row is no result yet
            continue
        new = fresh.loc[idx]
        why = _listed(irreproducible, *idx)
        if why is not None:
            out.irreproducible.append((*idx, why))
            continue
        if cut_by_wall_clock(ref) or cut_by_wall_clock(new):
            out.wall_clock.append((*idx, f"fresh {new.get('status')}, reference "
                                         f"{ref.get('status')}"))
            continue
        out.compared += 1
        cells = []
        for c in columns:
            a = new.get(c) if c in fresh.columns else None
            if _is_null(ref[c]) and not _is_null(a):  # the reference row predates the column
                out.unrecorded[c] = out.unrecorded.get(c, 0) + 1
                continue
            if values_differ(a, ref[c], rtol):
                cells.append(f"{c}: fresh {_show(a)}, reference {_show(ref[c])}")
        if cells:
            out.differing.append(TrialDiff(idx[0], int(idx[1]), cells))
    return out


def _show(v) -> str:
    if isinstance(v, (float, np.floating)):
        return f"{v:.10g}"
    text = repr(v) if isinstance(v, str) else str(v)
    return text if len(text) <= 80 else text[:77] + "..."


def _trial_list(pairs) -> str:
    by: dict[str, list[int]] = {}
    for c, t, *_ in pairs:
        by.setdefault(c, []).append(int(t))
    return "; ".join(f"{c} trials {','.join(map(str, sorted(ts)))}" for c, ts in by.items())


def format_diff(result: DiffResult, fresh_dir: Path, reference_dir: Path) -> str:
    lines = [f"{result.experiment}: fresh {fresh_dir} vs reference {reference_dir}",
             f"compared {result.compared} trials on {len(result.columns)} columns; "
             f"{len(result.differing)} differ; {len(result.missing_fresh)} reference trials "
             f"missing from the fresh run"]
    for d in result.differing:
        lines.append(f"  DIFFERS {d.condition} trial {d.trial}:")
        lines += [f"    {cell}" for cell in d.cells]
    if result.missing_fresh:
        lines.append(f"  MISSING from the fresh run: {_trial_list(result.missing_fresh)} "
                     "(run them, or select with --trials / --only)")
    if result.wall_clock:
        lines.append("left out, cut by a wall-clock limit (machine-dependent):")
        lines += [f"  {c} trial {t}: {why}" for c, t, why in result.wall_clock]
    if result.irreproducible:
        lines.append(f"left out, listed in results/reference/{IRREPRODUCIBLE}:")
        grouped: dict[tuple[str, str], list[int]] = {}
        for c, t, why in result.irreproducible:
            grouped.setdefault((c, why.strip()), []).append(int(t))
        lines += [f"  {c} trial{'s' if len(ts) > 1 else ''} {', '.join(map(str, ts))}: {why}"
                  for (c, why), ts in grouped.items()]
    if result.not_in_reference:
        lines.append(f"not in the reference (not compared): {_trial_list(result.not_in_reference)}")
    if result.unrecorded:
        lines.append("columns the reference rows do not record (made before the column existed; "
                     "not compared): " + ", ".join(f"{c} ({n} trials)"
                                                   for c, n in sorted(result.unrecorded.items())))
    if result.new_columns:
        lines.append(f"columns new in the fresh run (not compared): {', '.join(result.new_columns)}")
    lines.append("agree" if result.ok else "DIFFER")
    return "\n".join(lines)


def diff_dirs(experiment: str, fresh_dir: Path, reference_dir: Path, *, trials: int | None,
              only: str | None, rtol: float = 1e-6) -> DiffResult:
    """`diff_trials` of two experiment folders' consolidated tables."""
    return diff_trials(experiment, load_table(fresh_dir), load_table(reference_dir),
                       trials=trials, only=only, rtol=rtol,
                       irreproducible=known_irreproducible(Path(reference_dir).parent, experiment))
