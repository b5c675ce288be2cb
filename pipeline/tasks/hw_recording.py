"""The Rerun recording of a hardware trial (task kind hw_pushing).

Entities (world frame, m; rig seconds from the rig's start on the timeline `time`):
verdict (the trial's verdict: the stop and its reason among the failed checks);
world/block (the block's footprint, the rig's truth, at 50 Hz), world/estimate (the stage's
estimate of the block's centre), world/reference_now (where the reference is at each control
step), world/pusher (a disc), world/reference and world/path (the reference and the block's
path), world/pushes (the external pushes as arrows, 0.2 m per N s); phase (the stage's phase,
a text log at each change); series/tracking_error (m); per control step series/compute_time
(ms, with the control period, the step's deadline), series/iterations (the solver's, 0 where a
step did not solve), series/measurement_age (ms), series/command (vx, vy sent, m/s),
series/deadline_missed and series/solve_failed (1 at a step that missed its deadline or failed
its solve).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from common.colors import COLORS
from formulations.pusher_slider.model import footprint
from pipeline.recording import (VERDICT, Verdict, application_id, log_series,
                                log_verdict, series_view)

SAMPLE_HZ = 50.0
ARROW_M_PER_NS = 0.2


def record_hardware(path: Path, recording_id: str, traj: dict[str, np.ndarray],
                    verdict: Verdict) -> None:
    """Write a trial's trajectories and its verdict (the stops and their reasons among the
    failed checks) to an .rrd file at `path`."""
    rec = rr.RecordingStream(application_id("hw_pushing"), recording_id=recording_id)
    points = np.hstack([traj["x_ref"][:2], traj["block_true"][:2], traj["pusher_true"]])
    margin = float(traj["block_side_m"])
    lo, hi = points.min(axis=1) - margin, points.max(axis=1) + margin
    bounds = rrb.VisualBounds2D(x_range=[lo[0], hi[0]], y_range=[-hi[1], -lo[1]])  # y flipped
    rec.save(str(path), default_blueprint=rrb.Blueprint(rrb.Horizontal(
        rrb.Spatial2DView(origin="/", contents="world/**", name="top-down, world frame (m)",
                          visual_bounds=bounds),
        rrb.Vertical(rrb.TextDocumentView(origin=VERDICT, name="verdict"),
                     series_view("series/tracking_error", "tracking error (m)"),
                     rrb.Tabs(series_view("series/compute_time", "compute time (ms)"),
                              series_view("series/misses",
                                          "deadline missed / solve failed (1 at a step)"),
                              series_view("series/iterations", "solver iterations a step"),
                              series_view("series/command", "pusher command (m/s)"),
                              series_view("series/measurement_age", "measurement age (ms)"),
                              rrb.TextLogView(origin="phase", name="phase"))),
        column_shares=[3, 2]), collapse_panels=True))
    rec.log("world", rr.Transform3D(scale=[1.0, -1.0, 1.0]), static=True)  # y up on screen
    log_verdict(rec, verdict)
    t, block, pusher = traj["time_s"], traj["block_true"], traj["pusher_true"]
    keep = np.unique(np.searchsorted(t, np.arange(0.0, t[-1], 1.0 / SAMPLE_HZ)))
    times = rr.TimeColumn("time", duration=t[keep])
    side = float(traj["block_side_m"])
    outlines = np.stack([footprint(block[:, i], side) for i in keep])
    rec.send_columns("world/block", indexes=[times], columns=rr.LineStrips2D.columns(
        strips=outlines).partition([1] * len(keep)))
    rec.send_columns("world/pusher", indexes=[times], columns=rr.Points2D.columns(
        positions=pusher[:, keep].T).partition([1] * len(keep)))
    rec.log("world/pusher", rr.Points2D.from_fields(radii=0.005, colors=[[230, 140, 30]]),
            static=True)
    rec.log("world/reference", rr.LineStrips2D([traj["x_ref"][:2].T],
                                               colors=[COLORS["reference"]]), static=True)
    rec.log("world/path", rr.LineStrips2D([block[:2].T], colors=[COLORS["plant"]]), static=True)
    pushes = np.atleast_2d(traj["pushes"]).reshape(-1, 5)
    if len(pushes):
        rec.log("world/pushes", rr.Arrows2D(origins=pushes[:, 1:3] - ARROW_M_PER_NS * pushes[:, 3:5],
                                            vectors=ARROW_M_PER_NS * pushes[:, 3:5],
                                            colors=[[220, 40, 40]]), static=True)
    steps = rr.TimeColumn("time", duration=traj["step_time_s"])
    grey = [[90, 90, 90]]
    log_series(rec, "series/compute_time/step", steps, 1e3 * traj["compute_time_s"][None],
               ["compute time"], grey, True)
    stage = getattr(verdict.task, "stage", None)
    if stage is not None and len(traj["step_time_s"]):  # the deadline: one control period
        log_series(rec, "series/compute_time/period", steps,
                   np.full((1, len(traj["step_time_s"])), 1e3 * stage.period_s),
                   ["control period"], [[200, 0, 0]], True)
    log_series(rec, "series/measurement_age", steps, 1e3 * traj["measurement_age_s"][None],
               ["measurement age"], grey, True)
    err = np.hypot(*(block[:2, keep] - traj["x_ref"][:2, keep]))
    log_series(rec, "series/tracking_error", times, err[None], ["tracking error"],
               [COLORS["plant"]], False)
    if len(traj.get("step_phase", ())):
        _log_steps(rec, steps, traj)


def _log_steps(rec, steps, traj: dict[str, np.ndarray]) -> None:
    """What the live view shows of each control step (pipeline.tasks.hw_pushing's step
    series)."""
    log_series(rec, "series/misses/deadline", steps, traj["step_deadline_missed"][None],
               ["deadline missed"], [[220, 40, 40]], True)
    log_series(rec, "series/misses/solve", steps, traj["step_solve_failed"][None],
               ["solve failed"], [[120, 40, 160]], True)
    log_series(rec, "series/iterations", steps, traj["step_iterations"][None],
               ["solver iterations"], [[40, 110, 220]], True)
    log_series(rec, "series/command", steps, traj["step_command"], ["vx", "vy"],
               [[200, 60, 60], [60, 160, 60]], True)
    t, phase = traj["step_time_s"], traj["step_phase"]
    for k in np.flatnonzero(np.r_[True, phase[1:] != phase[:-1]]):
        rec.set_time("time", duration=float(t[k]))
        rec.log("phase", rr.TextLog(str(phase[k])))
    rec.send_columns("world/estimate", indexes=[steps], columns=rr.Points2D.columns(
        positions=traj["step_estimate"][:2].T).partition([1] * len(t)))
    rec.log("world/estimate", rr.Points2D.from_fields(radii=0.003, colors=[[40, 110, 220]]),
            static=True)
    on_track = np.isfinite(traj["step_reference"][0])
    rec.send_columns("world/reference_now", indexes=[rr.TimeColumn("time", duration=t[on_track])],
                     columns=rr.Points2D.columns(positions=traj["step_reference"][:2, on_track].T
                                                 ).partition([1] * int(on_track.sum())))
    rec.log("world/reference_now", rr.Points2D.from_fields(radii=0.004,
                                                           colors=[COLORS["reference"]]),
            static=True)
