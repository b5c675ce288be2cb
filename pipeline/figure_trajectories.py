"""The trajectory fields each figure draws, shipped with a reference so that every figure can
be drawn from results/reference/ alone.

A reference keeps, of each of its rows' trajectory files, the fields that its experiment's
figures (`report.figures`) draw, in float32 where they are floating point, compressed, under
results/reference/<experiment>/trajectories/. A path drawn as a line is thinned along its
last (time) axis to at most the samples given, its last sample kept (the rig's truth at 1 kHz:
one sample in 27 on the circle). A file ships only from the run that made the row: its sha256
must be the one the row recorded (`files_sha256`).
"""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pandas as pd

from pipeline.trial import file_intact

PATH_SAMPLES = 2000   # a drawn path's samples at most
_PATHS = {"x_ref": PATH_SAMPLES, "block_true": PATH_SAMPLES, "pusher_true": PATH_SAMPLES,
          "pushes": None}
# figure file -> the trajectory fields it reads (pipeline.figures), each with the samples
# kept at most (None: all)
FIELDS = {
    "fig3.png": {"solve_time_s": None, "initial_solve": None, "x_rollout": None, "x_ref": None},
    "fig4a.png": {"x_rollout": None, "x_ref": None},
    "fig5.png": _PATHS,
    "fig6.png": _PATHS,
}
FOLDER = "trajectories"


class TrajectoryRefused(RuntimeError):
    """A trajectory file cannot ship with the reference; the message says which and why."""


def fields_for(figures: list[str]) -> dict[str, int | None]:
    """The fields that the figures named draw, each with the samples kept at most (the most
    any of them asks for); empty: ship no files."""
    out: dict[str, int | None] = {}
    for fig in figures:
        for name, most in FIELDS.get(fig, {}).items():
            all_of = most is None or (name in out and out[name] is None)
            out[name] = None if all_of else max(out.get(name, 0), most)
    return out


def ship(rows: pd.DataFrame, fresh_dir: Path, ref_dir: Path, figures: list[str]) -> int:
    """Write the figure fields of each row's trajectory file from `fresh_dir` into `ref_dir`,
    after checking the file is the one the row recorded; return how many were written."""
    fields = fields_for(figures)
    if not fields:
        return 0
    written = 0
    for row in rows.to_dict("records"):
        name = row.get("trajectory_file")
        if not isinstance(name, str):
            continue
        source = fresh_dir / name
        if not source.exists():
            raise TrajectoryRefused(f"{source}: missing; a figure of {ref_dir.name} draws it")
        if not file_intact(fresh_dir, row, name):
            raise TrajectoryRefused(f"{source}: not the file its row recorded (files_sha256); "
                                    "trajectories ship only from the run that made the rows")
        with np.load(source) as full:
            kept = {k: _compact(_thinned(full[k], most)) for k, most in fields.items()
                    if k in full}
        target = ref_dir / name
        target.parent.mkdir(parents=True, exist_ok=True)
        np.savez_compressed(target, **kept)
        written += 1
    return written


def drop(ref_dir: Path, conditions: list[str] | None) -> None:
    """Remove the shipped trajectories of `conditions` (None: of every condition) before their
    rows are replaced."""
    folder = ref_dir / FOLDER
    for c in conditions if conditions is not None else ["*"]:
        for f in folder.glob(f"{c}__trial*.npz"):
            f.unlink()
    if folder.exists() and not any(folder.iterdir()):
        shutil.rmtree(folder)


def shipped_files(ref_dir: Path) -> list[str]:
    """The shipped trajectory files, relative to the reference folder, sorted."""
    return sorted(str(p.relative_to(ref_dir)) for p in (ref_dir / FOLDER).glob("*.npz"))


def _thinned(a: np.ndarray, most: int | None) -> np.ndarray:
    """`a` with every k-th sample along its last axis, and its last, so that at most `most`
    (+1) remain."""
    if most is None or a.ndim == 0 or a.shape[-1] <= most:
        return a
    keep = np.unique(np.r_[np.arange(0, a.shape[-1], -(-a.shape[-1] // most)), a.shape[-1] - 1])
    return a[..., keep]


def _compact(a: np.ndarray) -> np.ndarray:
    return a.astype(np.float32) if np.issubdtype(a.dtype, np.floating) else a
