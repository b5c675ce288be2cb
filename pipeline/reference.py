"""Regenerate a shipped reference from a fresh run, on purpose: `make reference EXP=NAME`.

Usage: python -m pipeline.reference EXPERIMENT.yaml [--only PATTERN] [--out ROOT]
       [--reference ROOT] [--allow-dirty]
       python -m pipeline.reference EXPERIMENT.yaml --retabulate [--reference ROOT]
       python -m pipeline.reference EXPERIMENT.yaml --trajectories [--out ROOT]

The fresh run's rows (results/<name>/trials.parquet) must cover the YAML's whole matrix (every
available condition selected by --only, trials 0..trials-1) and come from the code as it is
now, committed (a reference names the commit that made it; --allow-dirty records the commit
as '-dirty'). With --only the selected conditions' rows replace theirs and the others are
kept. The condition tables are rebuilt and `MANIFEST.json` records each file's sha256 and,
per regeneration, the commit, the machine, the date and the conditions; a test checks every
reference against its manifest, so this is the only way results/reference/ changes.
--retabulate rebuilds only the condition tables from the reference's own rows (after a fix to
the report), and records that in the history too. A reference also ships the trajectory fields
its figures draw (pipeline.figure_trajectories); --trajectories adds them to a reference from
the run that made its rows (each file's sha256 the one its row recorded).
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import platform
import subprocess
import sys
from pathlib import Path

import pandas as pd

from pipeline.cli import REFERENCE, RESULTS
from pipeline.config import ConfigError, load_experiment
from pipeline import figure_trajectories
from pipeline.diff import diff_trials, format_diff
from pipeline.provenance import ROOT, code_folders, code_hash, cpu_model, git_commit, utc_now
from pipeline.report import write_report
from pipeline.runner import SKIPPED_FILE
from pipeline.statuses import MIN_CPU_SHARE, starved_rows
from pipeline.store import TABLE, UnreadableResults, load_table

MANIFEST = "MANIFEST.json"
SHIPPED = (TABLE, SKIPPED_FILE, "table.md", "table.csv", "table.tex")


class ReferenceRefused(RuntimeError):
    """The fresh run cannot become a reference; the message says why."""


def file_hashes(folder: Path) -> dict[str, str]:
    names = [n for n in SHIPPED if (folder / n).exists()] + \
        figure_trajectories.shipped_files(folder)
    return {name: hashlib.sha256((folder / name).read_bytes()).hexdigest() for name in names}


def read_manifest(folder: Path) -> dict:
    path = folder / MANIFEST
    return json.loads(path.read_text()) if path.exists() else {"files": {}, "history": []}


def uncommitted(paths: list[str]) -> str:
    """`git status --porcelain` of `paths` (empty when they are committed)."""
    return subprocess.run(["git", "status", "--porcelain", "--", *paths], cwd=ROOT,
                          capture_output=True, text=True, timeout=30).stdout.strip()


def regenerate(yaml_path: Path, fresh_root: Path, reference_root: Path, only: str | None,
               allow_dirty: bool) -> str:
    """Write the reference of `yaml_path` from its fresh rows; return a report of what moved."""
    exp = load_experiment(yaml_path)
    fresh_dir, ref_dir = fresh_root / exp.name, reference_root / exp.name
    _require_committed(yaml_path, allow_dirty)
    fresh = load_table(fresh_dir)
    skipped = json.loads((fresh_dir / SKIPPED_FILE).read_text()) \
        if (fresh_dir / SKIPPED_FILE).exists() else {}
    selected = [c.name for c in exp.select(only) if c.name not in skipped]
    if not selected:
        raise ReferenceRefused(f"no available condition matches {only!r}")
    counts = {c.name: c.trial_count(exp.trials) for c in exp.conditions}
    rows = fresh[fresh.condition.isin(selected) & (fresh.trial < fresh.condition.map(counts))]
    have = set(zip(rows.condition, rows.trial))
    missing = [f"{c} trial {t}" for c in selected for t in range(counts[c]) if (c, t) not in have]
    if missing:
        raise ReferenceRefused(f"{fresh_dir} lacks {len(missing)} trials of the YAML's matrix "
                               f"(first: {', '.join(missing[:5])}); run the experiment in full")
    stale = sorted(set(rows.code_hash) - {code_hash()})
    if stale:
        raise ReferenceRefused(f"{fresh_dir} holds rows of other code (code hash "
                               f"{stale[0][:12]}); run the experiment again")
    starved = starved_rows(rows)
    if not starved.empty:
        first = ", ".join(f"{r.condition} trial {r.trial} ({r.cpu_share:.0%})"
                          for r in starved.head(3).itertuples())
        raise ReferenceRefused(f"{fresh_dir}: {len(starved)} rows ran starved of CPU, on a CPU "
                               f"for less than {MIN_CPU_SHARE:.0%} of their wall time, so their "
                               f"times are not their own (first: {first}); rerun each with "
                               f"python -m pipeline run {yaml_path} --force --only CONDITION "
                               f"--trial K on a machine with a core for each worker")
    old = load_table(ref_dir) if (ref_dir / TABLE).exists() else pd.DataFrame()
    kept = old[~old.condition.isin(selected)] if only is not None and not old.empty else \
        pd.DataFrame()
    table = pd.concat([kept, rows], ignore_index=True) if not kept.empty else rows
    table = table.sort_values(["condition", "trial"], kind="stable").reset_index(drop=True)
    ref_dir.mkdir(parents=True, exist_ok=True)
    old_skipped = json.loads((ref_dir / SKIPPED_FILE).read_text()) \
        if only is not None and (ref_dir / SKIPPED_FILE).exists() else {}
    names = {c.name for c in exp.select(only)}
    merged_skipped = {k: v for k, v in old_skipped.items() if k not in names} | \
        {k: v for k, v in skipped.items() if k in names}
    figure_trajectories.drop(ref_dir, selected if only is not None else None)
    figure_trajectories.ship(rows, fresh_dir, ref_dir, exp.report.figures)
    _write_atomic(ref_dir / TABLE, lambda p: table.to_parquet(p, index=False))
    _write_atomic(ref_dir / SKIPPED_FILE, lambda p: p.write_text(json.dumps(merged_skipped,
                                                                            indent=2)))
    write_report(exp, ref_dir)
    _record(exp, ref_dir, {"conditions": selected, "trials": exp.trials, "rows": int(len(rows)),
                           "from": str(fresh_dir)})
    if old.empty:
        return f"{ref_dir}: new reference, {len(rows)} rows"
    moved = diff_trials(exp.name, table, old, only=only)
    return f"{ref_dir}: {len(rows)} rows replaced\nwhat moved against the previous reference:\n" + \
        format_diff(moved, ref_dir, Path("(previous reference)"))


def retabulate(yaml_path: Path, reference_root: Path, allow_dirty: bool) -> str:
    """Rebuild a reference's condition tables from its own rows with the report code as it is
    now (after a fix to the report); the rows are not touched. Return which files changed."""
    exp = load_experiment(yaml_path)
    ref_dir = reference_root / exp.name
    _require_committed(yaml_path, allow_dirty)
    table = load_table(ref_dir)
    before = file_hashes(ref_dir)
    write_report(exp, ref_dir)
    after = file_hashes(ref_dir)
    _record(exp, ref_dir, {"retabulated": True, "rows": int(len(table))})
    changed = sorted(name for name in after if before.get(name) != after[name])
    return f"{ref_dir}: tables rebuilt from its {len(table)} rows; changed: " + \
        (", ".join(changed) or "none")


def add_trajectories(yaml_path: Path, fresh_root: Path, reference_root: Path,
                     allow_dirty: bool) -> str:
    """Ship the figure trajectories of a reference's own rows from the run that made them."""
    exp = load_experiment(yaml_path)
    ref_dir = reference_root / exp.name
    _require_committed(yaml_path, allow_dirty)
    table = load_table(ref_dir)
    written = figure_trajectories.ship(table, fresh_root / exp.name, ref_dir, exp.report.figures)
    _record(exp, ref_dir, {"trajectories": written, "from": str(fresh_root / exp.name)})
    return f"{ref_dir}: {written} trajectory files shipped for {', '.join(exp.report.figures)}"


def _require_committed(yaml_path: Path, allow_dirty: bool) -> None:
    dirty = uncommitted([*code_folders(), str(Path(yaml_path).resolve().parent)])
    if dirty and not allow_dirty:
        raise ReferenceRefused(f"uncommitted changes in the code or the experiments:\n{dirty}\n"
                               "commit them first: a reference names the commit that made it")


def _record(exp, ref_dir: Path, entry: dict) -> None:
    """Update the manifest's file hashes and append this regeneration to its history."""
    manifest = read_manifest(ref_dir)
    manifest["experiment"] = exp.name
    manifest["files"] = file_hashes(ref_dir)
    manifest["history"].append({
        "date": utc_now(), "commit": git_commit(), "code_hash": code_hash(),
        "machine": {"cpu": cpu_model(), "cores": len(os.sched_getaffinity(0)),
                    "hostname": platform.node(), "python": platform.python_version()},
        **entry})
    _write_atomic(ref_dir / MANIFEST, lambda p: p.write_text(json.dumps(manifest, indent=2)
                                                             + "\n"))


def _write_atomic(path: Path, write) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    write(tmp)
    os.replace(tmp, path)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pipeline.reference", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("file", help="experiment YAML")
    ap.add_argument("--only", help="shell-style pattern: replace these conditions' rows only")
    ap.add_argument("--out", help="root of the fresh run (default: results/)")
    ap.add_argument("--reference", help="reference root (default: results/reference/)")
    ap.add_argument("--allow-dirty", action="store_true",
                    help="accept uncommitted code (the commit is recorded as '-dirty')")
    ap.add_argument("--retabulate", action="store_true",
                    help="rebuild the reference's tables from its own rows (no fresh run)")
    ap.add_argument("--trajectories", action="store_true",
                    help="ship the trajectories its figures draw from the run that made its rows")
    args = ap.parse_args(argv)
    if args.retabulate and (args.only or args.out or args.trajectories):
        ap.error("--retabulate rebuilds every table of the reference from its own rows; "
                 "it takes no --only, --out or --trajectories")
    if args.trajectories and args.only:
        ap.error("--trajectories ships the files of every row of the reference; it takes no "
                 "--only")
    reference_root = Path(args.reference) if args.reference else REFERENCE
    fresh_root = Path(args.out) if args.out else RESULTS
    try:
        if args.retabulate:
            print(retabulate(Path(args.file), reference_root, args.allow_dirty))
        elif args.trajectories:
            print(add_trajectories(Path(args.file), fresh_root, reference_root,
                                   args.allow_dirty))
        else:
            print(regenerate(Path(args.file), fresh_root, reference_root, args.only,
                             args.allow_dirty))
    except ConfigError as exc:
        print("\n".join([f"{args.file}: {len(exc.errors)} error(s):", *exc.errors]),
              file=sys.stderr)
        return 2
    except (ReferenceRefused, UnreadableResults, figure_trajectories.TrajectoryRefused) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
