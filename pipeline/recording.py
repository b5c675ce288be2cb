"""Rerun recordings: what the task kinds' recordings share (the scalar-series writer, the
trial's verdict, the application id), and reading recordings back into numpy (tests,
figures): scalar series, line strips, the verdict. Each task kind writes its own recordings
(pipeline.tasks.pushing.recording, pipeline.tasks.arm_recording, pipeline.tasks.hw_recording)."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

VERDICT = "verdict"  # the entity of the verdict's text panel


def application_id(task_kind: str) -> str:
    """One application id per task kind: the viewer keeps one layout per application id, so
    recordings of two kinds opened together keep their own."""
    return f"stc_cip_{task_kind}"


@dataclass(frozen=True)
class Verdict:
    """What a trial's row says of it, for its recording: success, the failed checks' messages,
    the solver's status, the task's metrics by name, and the task's config (its tolerances)."""

    success: bool
    reasons: tuple[str, ...] = ()
    status: str = ""
    metrics: dict[str, Any] = field(default_factory=dict)
    task: Any = None

    @classmethod
    def of(cls, row: dict, metric_names, task) -> "Verdict":
        reasons = tuple(r for r in str(row.get("failure_reason") or "").split("; ") if r)
        return cls(bool(row.get("success")), reasons, str(row.get("status", "")),
                   {k: row[k] for k in metric_names if k in row}, task)

    def markdown(self, details: list[str] = ()) -> str:
        """The text panel: the verdict, each failed check, `details` (the task's own lines),
        the solver's status and the metrics."""
        lines = [f"## {'SUCCESS' if self.success else 'FAILED'}", ""]
        lines += [f"- failed: {r}" for r in self.reasons]
        lines += [f"- {d}" for d in details]
        lines += ["", f"solver status: `{self.status}`", "", "| metric | value |", "|---|---|"]
        lines += [f"| {k} | {_show(v)} |" for k, v in self.metrics.items()]
        return "\n".join(lines)


def _show(v) -> str:
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def log_verdict(rec, verdict: Verdict, details: list[str] = ()) -> None:
    """The verdict as a markdown panel at `verdict` and as recording properties (success,
    status, the failed checks)."""
    import rerun as rr
    rec.log(VERDICT, rr.TextDocument(verdict.markdown(list(details)),
                                     media_type=rr.MediaType.MARKDOWN), static=True)
    rec.send_property("verdict", rr.AnyValues(success=verdict.success, status=verdict.status,
                                               failed_checks=list(verdict.reasons) or [""]))


def read_application_id(path: Path) -> str:
    """The application id of a recording's (first) store."""
    import rerun.chunk as rrc
    return rrc.RrdReader(str(path)).recordings()[0].application_id


def read_verdict(path: Path) -> str:
    """The verdict panel's markdown of a recording ('' without one)."""
    for chunk in chunks(path):
        if chunk.entity_path == f"/{VERDICT}":
            batch = chunk.to_record_batch()
            for name in batch.schema.names:
                if name.endswith(":text"):
                    return str(batch.column(name)[0].as_py()[0])
    return ""


def series_view(origin: str, name: str):
    """A time-series view that opens on the whole recording (the viewer's default is a
    window trailing the cursor)."""
    import rerun.blueprint as rrb
    whole = rrb.TimeRange(start=rrb.TimeRangeBoundary.infinite(),
                          end=rrb.TimeRangeBoundary.infinite())
    return rrb.TimeSeriesView(origin=origin, name=name, axis_x=rrb.TimeAxis(view_range=whole))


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
