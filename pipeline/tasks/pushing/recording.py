"""Rerun recordings of a pushing trial's trajectories (planning and closed-loop episodes), with
a default blueprint.

Entities (world frame, metres, seconds on the timeline `time`):
- world/slider (footprint), world/pusher, world/force (contact force arrow on the slider,
  0.05 m per N), per knot; world/reference (desired path) and world/path (executed path);
- time series, several lines per entity: series/state/<x_ref|x_plan|x_rollout> (x, y, theta,
  py), series/force (fn, ft in N), series/slip (dpy in m/s), series/mode (plan, plant; 0 stick,
  1 slide_left, 2 slide_right, 3 separate);
- closed-loop episodes also: world/horizon (the predicted slider path of each control step's
  solution), series/command (the world-frame pusher velocity applied, m/s) and series/solver
  (solve time in ms, iterations, constraint violation per step).
The blueprint shows a top-down 2D view beside time series of forces, slip velocity and modes.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

STATE_NAMES = ("x", "y", "theta", "py")


@lru_cache(maxsize=1)
def blueprint() -> rrb.Blueprint:
    return rrb.Blueprint(rrb.Horizontal(
        rrb.Spatial2DView(origin="world", name="top-down (world frame, m)"),
        rrb.Vertical(
            rrb.TimeSeriesView(origin="series/force", name="contact force on slider (N)"),
            rrb.TimeSeriesView(origin="series/slip", name="slip velocity dpy (m/s)"),
            rrb.TimeSeriesView(origin="series/mode", name="friction mode per knot"),
            rrb.TimeSeriesView(origin="series/command", name="pusher velocity command (m/s)"),
            rrb.TimeSeriesView(origin="series/solver", name="solver per control step"),
        ), column_shares=[3, 2]))


def footprint(pose: np.ndarray, side: float) -> np.ndarray:
    """Closed outline (5, 2) of a square slider at pose (x, y, theta)."""
    h = side / 2
    corners = np.array([[-h, -h], [h, -h], [h, h], [-h, h], [-h, -h]])
    c, s = np.cos(pose[2]), np.sin(pose[2])
    return corners @ np.array([[c, s], [-s, c]]) + pose[:2]


def record_pushing(path: Path, recording_id: str, traj: dict[str, np.ndarray]) -> None:
    """Write `traj` (time_s, x_ref, x_rollout, optional x_plan, u_plan, mode_plan, mode_plant,
    slider_side_m; for episodes x_horizon (steps, 4, N+1), solve_time_s, iterations,
    constraint_violation, pusher_velocity_world) to an .rrd file at `path`; inputs, modes,
    commands and solver figures are per
    step (one fewer than the times)."""
    rec = rr.RecordingStream("stc_cip", recording_id=recording_id)
    rec.save(str(path), default_blueprint=blueprint())
    t = traj["time_s"]
    side = float(traj["slider_side_m"])
    times = rr.TimeColumn("time", duration=t)
    knots = rr.TimeColumn("time", duration=t[:-1])
    u = traj["u_plan"]
    series = [*((f"series/state/{name}", times, STATE_NAMES, traj[name])
                for name in ("x_ref", "x_plan", "x_rollout") if name in traj),
              ("series/force", knots, ("fn", "ft"), u[:2]),
              ("series/slip", knots, ("dpy",), u[2:]),
              ("series/mode", knots, ("plan", "plant"),
               np.vstack([traj["mode_plan"], traj["mode_plant"]]).astype(float))]
    if "x_horizon" in traj:
        series.append(("series/solver", knots, ("solve time (ms)", "iterations", "violation"),
                       np.vstack([1e3 * traj["solve_time_s"], traj["iterations"],
                                  traj["constraint_violation"]]).astype(float)))
        series.append(("series/command", knots, ("vx", "vy"), traj["pusher_velocity_world"]))
        strips = np.ascontiguousarray(traj["x_horizon"][:, :2].transpose(0, 2, 1))  # (steps, N+1, 2)
        rec.send_columns("world/horizon", indexes=[knots],
                         columns=rr.LineStrips2D.columns(strips=strips).partition([1] * len(strips)))
    for entity, index, names, values in series:
        rec.log(entity, rr.SeriesLines(names=list(names)), static=True)
        rec.send_columns(entity, indexes=[index], columns=rr.Scalars.columns(scalars=values.T))
    rec.log("world/reference", rr.LineStrips2D([traj["x_ref"][:2].T], colors=[[150, 150, 150]]),
            static=True)
    x = traj["x_rollout"]
    rec.log("world/path", rr.LineStrips2D([x[:2].T], colors=[[40, 110, 220]]), static=True)
    c, s = np.cos(x[2]), np.sin(x[2])
    tips = x[:2] + np.vstack([c * (-side / 2) - s * x[3], s * (-side / 2) + c * x[3]])
    outlines = np.array([footprint(x[:, k], side) for k in range(len(t))])  # (T, 5, 2)
    rec.send_columns("world/slider", indexes=[times],
                     columns=rr.LineStrips2D.columns(strips=outlines).partition([1] * len(t)))
    rec.send_columns("world/pusher", indexes=[times],
                     columns=rr.Points2D.columns(positions=tips.T).partition([1] * len(t)))
    nk = u.shape[1]  # forces act over the knots' steps
    force = 0.05 * np.vstack([c[:nk] * u[0] - s[:nk] * u[1], s[:nk] * u[0] + c[:nk] * u[1]])
    rec.send_columns("world/force", indexes=[knots],
                     columns=rr.Arrows2D.columns(origins=tips[:, :nk].T,
                                                 vectors=force.T).partition([1] * nk))
    rec.flush()
    rec.disconnect()
