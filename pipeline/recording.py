"""Rerun recordings: the scalar-series writer the task kinds' recordings share, and reading
recordings back into numpy (tests, figures): scalar series and line strips. Each task kind
writes its own recordings (pipeline.tasks.pushing.recording, pipeline.tasks.arm_recording)."""
from __future__ import annotations

from pathlib import Path

import numpy as np


def log_series(rec, entity: str, index, values: np.ndarray, names: list[str], colors,
               step: bool) -> None:
    """Scalar lines `names` of one entity: values (lines, T) over `index` (a TimeColumn),
    drawn as steps (held until the next value) when `step`."""
    import rerun as rr
    rec.log(entity, rr.SeriesLines(names=names, colors=colors,
                                   interpolation_mode="StepAfter" if step else None),
            static=True)
    rec.send_columns(entity, indexes=[index],
                     columns=rr.Scalars.columns(scalars=np.asarray(values, float).T))


def chunks(path: Path) -> list:
    """Every chunk of a recording, in file order; also a stream saved by a viewer (`rerun
    --save`), which has no footer and is read whole."""
    import warnings

    import rerun.chunk as rrc
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="RRD file has no footer")
        return list(rrc.RrdReader(str(path)).stream().to_chunks())


def read_series(path: Path) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Scalar time series of a recording: entity path -> (time (T,) in s, values (T, lines))."""
    out: dict[str, tuple[list, list]] = {}
    for chunk in chunks(path):
        batch = chunk.to_record_batch()
        names = batch.schema.names
        if "Scalars:scalars" not in names or "time" not in names:
            continue
        t, v = out.setdefault(chunk.entity_path, ([], []))
        ns = batch.column("time").cast("int64").to_numpy()  # durations are stored in ns
        t += list(ns / 1e9)
        v += [x.as_py() for x in batch.column("Scalars:scalars")]
    series = {}
    for k, (t, v) in out.items():
        order = np.argsort(t, kind="stable")
        series[k] = (np.asarray(t)[order], np.asarray(v)[order])
    return series


def _timed_column(path: Path, entity: str, column: str) -> list[tuple[int, object]]:
    """(time in ns, first value of `column`) of every row of `entity`, in time order."""
    rows = []
    for chunk in chunks(path):
        if chunk.entity_path != entity:
            continue
        batch = chunk.to_record_batch()
        times = batch.column("time").cast("int64").to_numpy()
        rows += [(t, v[0]) for t, v in zip(times, batch.column(column).to_pylist())]
    rows.sort(key=lambda r: r[0])
    return rows


def read_strips(path: Path, entity: str) -> np.ndarray:
    """The one line strip per time step of `entity` (e.g. "/world/slider"), in time order:
    (T, points, 2) in m, world frame (stored as float32)."""
    return np.array([np.array(s) for _, s in _timed_column(path, entity, "LineStrips2D:strips")])


def read_states(path: Path, entity: str) -> tuple[np.ndarray, list[str]]:
    """The named states of `entity` (e.g. "/modes/plan") in time order: times (s), names."""
    rows = _timed_column(path, entity, "StateChange:state")
    return np.array([t for t, _ in rows]) / 1e9, [s for _, s in rows]
