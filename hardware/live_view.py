"""Live viewing: a running hardware trial streamed to a Rerun viewer, one message per step.

`python -m pipeline run EXPERIMENT.yaml --live [URL]` sets the hardware task's `live` to the
viewer's gRPC address (default Rerun's own, `rerun+http://127.0.0.1:9876/proxy`: start `rerun`
first); every trial of a hardware experiment then streams its control steps there as they happen, as
well as writing its recording at the end. A step only hands its row to a queue; a thread of
its own builds the Rerun messages (about 1 ms a step, with spikes of several ms: not on the
control loop) and the SDK sends them from its own. A full queue drops the step (counted), so
no viewer, a slow one or a closed one never holds up the stage.

Entities (world frame, m; timeline `time`, the rig clock's stamp as a date and time, which
on a real rig is ROS time): world/block
(the stage's estimate of the block, its footprint), world/pusher, world/reference (the
reference's point now), world/plan (the plan's predicted block positions over the horizon),
series/tracking_error (m, estimate against reference), series/compute_time (ms),
series/measurement_age (ms), phase (text: the stage's phase on each step).
"""
from __future__ import annotations

import queue
import sys
import threading

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from common.colors import COLORS
from formulations.pusher_slider.model import footprint

FLUSH_S = 2.0  # how long a trial's end waits for the viewer to take the rest, s (plus the
# SDK's own connection timeout when no viewer ever answered)
QUEUE_STEPS = 300  # steps waiting to be logged before new ones are dropped (10 s at 30 Hz)
DEFAULT_URL = "rerun+http://127.0.0.1:9876/proxy"


class LiveView:
    """A stream of one trial's steps to the viewer at `url` (`recording_id` names the trial;
    `side_m` is the block's side, m)."""

    def __init__(self, url: str, recording_id: str, side_m: float):
        self.side = side_m
        # its own application id: the viewer keeps one layout per id, and the live layout is
        # not the trial recording's (pipeline.recording.application_id)
        self.rec = rr.RecordingStream("stc_cip_hw_live", recording_id=recording_id)
        self.rec.connect_grpc(url, default_blueprint=rrb.Blueprint(rrb.Horizontal(
            rrb.Spatial2DView(origin="/", contents="world/**", name="live, world frame (m)"),
            rrb.Vertical(rrb.TimeSeriesView(origin="series/tracking_error",
                                            name="tracking error (m)"),
                         rrb.TimeSeriesView(origin="series/compute_time",
                                            name="compute time (ms)"),
                         rrb.TextLogView(origin="phase", name="phase")),
            column_shares=[3, 2]), collapse_panels=True))
        self.rec.log("world", rr.Transform3D(scale=[1.0, -1.0, 1.0]), static=True)  # y up
        self.rec.log("world/pusher", rr.Points2D.from_fields(radii=0.005,
                                                            colors=[[200, 60, 60]]), static=True)
        self.phase = ""
        self.dropped = 0
        self._steps: queue.Queue = queue.Queue(maxsize=QUEUE_STEPS)
        self._logger = threading.Thread(target=self._log_steps, daemon=True)
        self._logger.start()

    def step(self, row: dict, horizon: np.ndarray | None) -> None:
        """One control step: the stage's row (t, phase, x, x_ref, pusher_xy, compute_s, age_s)
        and the plan's predicted states (4, N+1), if this step solved; queued, not logged."""
        try:
            self._steps.put_nowait((row, horizon))
        except queue.Full:
            self.dropped += 1

    def _log_steps(self) -> None:
        while (item := self._steps.get()) is not None:
            self._log(*item)

    def _log(self, row: dict, horizon: np.ndarray | None) -> None:
        rec = self.rec
        rec.set_time("time", timestamp=float(row["t"]))
        x = np.asarray(row["x"], float)
        rec.log("world/block", rr.LineStrips2D([footprint(x, self.side)],
                                               colors=[COLORS["plant"]]))
        rec.log("world/pusher", rr.Points2D.from_fields(positions=[row["pusher_xy"]]))
        if row["phase"] != self.phase:
            self.phase = row["phase"]
            rec.log("phase", rr.TextLog(self.phase))
        if not row["solved"]:
            return
        ref = np.asarray(row["x_ref"], float)
        rec.log("world/reference", rr.Points2D([ref[:2]], radii=0.004,
                                               colors=[COLORS["reference"]]))
        if horizon is not None:
            rec.log("world/plan", rr.LineStrips2D([horizon[:2].T], colors=[COLORS["plan"]]))
        rec.log("series/tracking_error", rr.Scalars(float(np.hypot(*(x[:2] - ref[:2])))))
        rec.log("series/compute_time", rr.Scalars(1e3 * float(row["compute_s"])))
        rec.log("series/measurement_age", rr.Scalars(1e3 * float(row["age_s"])))

    def close(self) -> None:
        """Log what is queued, send what is buffered (a bounded wait) and disconnect; an
        unreachable viewer and dropped steps are reported on stderr, never raised (the trial
        and its recording stand)."""
        self._steps.put(None)
        self._logger.join()
        if self.dropped:
            print(f"live view: {self.dropped} steps dropped (the viewer fell behind)",
                  file=sys.stderr)
        try:
            self.rec.flush(timeout_sec=FLUSH_S)
        except RuntimeError as exc:
            print(f"live view: {exc}; the trial's recording is written as usual",
                  file=sys.stderr)
        self.rec.disconnect()
