"""Rerun recordings of a pushing trial (a plan rolled out, or a closed-loop episode), with a
default blueprint built for what the trial has.

Entities (world frame, m, rad; seconds on the timeline `time`):
- world/slider (footprint), world/pusher (a disc of 4 mm radius at the contact point),
  world/force (contact force on the slider, 0.05 m per N), per knot; world/reference (the
  desired path), world/plan (a plan's path), world/path (the executed one), world/scale (a
  0.1 m bar); episodes also
  world/horizon (the slider path each control step's solution predicts);
- series/position/<reference|plan|plant> (lines x, y; m), series/heading/<...> (rad),
  series/contact_point/<plan|plant> (py, m): the states;
- series/force (lines fn, ft; N), series/slip (dpy, m/s): the inputs per knot (held over it);
- modes/<plan|plant>: the contact mode per knot by name (stick, slide left, slide right,
  separate), in a state timeline;
- episodes also: series/tracking_error (m, the plant's position from the reference's at the
  same time, with the episode's final error tolerance), series/command (lines vx, vy: world-frame pusher velocity, m/s),
  series/solve_time (ms), series/iterations and series/violation (largest) per control step.

The blueprint: the top-down view (world y up) on fixed bounds around the paths (it does not
re-frame as time moves), beside tabs of time series (state, contact, and for episodes command and
solver), one view per quantity and unit; panels for data a trial does not have are left out.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from common.colors import COLORS
from formulations.pusher_slider.model import MODE_NAMES, footprint
from pipeline.recording import (VERDICT, Verdict, application_id, log_series,
                                log_verdict, series_view)
from pipeline.tasks.pushing.tracking import tracking_errors

PUSHER_RADIUS_M = 0.004  # drawn size of the pusher
FORCE_SCALE_M_PER_N = 0.05
SCALE_BAR_M = 0.1
STATES = {"x_ref": "reference", "x_plan": "plan", "x_rollout": "plant"}


def bounds(traj: dict, margin: float) -> tuple[list[float], list[float]]:
    """x and y ranges (m) holding every path of the trial with `margin` around them."""
    points = np.hstack([traj[k][:2] for k in STATES if k in traj])
    lo, hi = points.min(axis=1) - margin, points.max(axis=1) + margin
    return [float(lo[0]), float(hi[0])], [float(lo[1]), float(hi[1])]


def blueprint(traj: dict) -> rrb.Blueprint:
    side = float(traj["slider_side_m"])
    x_range, y_range = bounds(traj, side)
    state = rrb.Vertical(
        series_view("series/position", "position x, y (m)"),
        series_view("series/heading", "heading theta (rad)"),
        series_view("series/contact_point", "contact point py (m)"),
        name="state")
    contact = rrb.Vertical(
        series_view("series/force", "contact force fn, ft (N)"),
        series_view("series/slip", "slip velocity dpy (m/s)"),
        rrb.StateTimelineView(origin="modes", name="contact mode per knot"),
        name="contact")
    tabs = [state, contact]
    if "x_horizon" in traj:
        tabs.insert(0, rrb.Vertical(series_view("series/tracking_error",
                                                "tracking error to the reference (m)"),
                                    name="tracking"))
        tabs.append(rrb.Vertical(
            series_view("series/command", "pusher velocity command (m/s)"),
            name="command"))
        tabs.append(rrb.Vertical(
            series_view("series/solve_time", "solve time per step (ms)"),
            series_view("series/iterations", "solver iterations per step"),
            series_view("series/violation", "constraint violation per step"),
            name="solver"))
    return rrb.Blueprint(rrb.Horizontal(
        # the view's own frame has y down (image convention): "world" is logged under a
        # transform that flips y, so the world's y axis points up and turns keep their sense
        rrb.Spatial2DView(origin="/", contents="world/**", name="top-down, world frame (m)",
                          visual_bounds=rrb.VisualBounds2D(
                              x_range=x_range, y_range=[-y_range[1], -y_range[0]])),
        rrb.Vertical(rrb.TextDocumentView(origin=VERDICT, name="verdict"), rrb.Tabs(*tabs),
                     row_shares=[1, 3]), column_shares=[3, 2]), collapse_panels=True)


def record_pushing(path: Path, recording_id: str, traj: dict[str, np.ndarray],
                   verdict: Verdict) -> None:
    """Write `traj` (time_s, x_ref, x_rollout, optional x_plan, u_plan, mode_plan, mode_plant,
    slider_side_m; for episodes x_horizon (steps, 4, N+1), solve_time_s, iterations,
    constraint_violation, pusher_velocity_world) and the trial's verdict to an .rrd file at
    `path`; inputs, modes, commands and solver figures are per step (one fewer than the
    times)."""
    rec = rr.RecordingStream(application_id("qs_mpc" if "x_horizon" in traj else "qs_planning"),
                             recording_id=recording_id)
    rec.save(str(path), default_blueprint=blueprint(traj))
    rec.log("world", rr.Transform3D(scale=[1.0, -1.0, 1.0]), static=True)  # y up on screen
    log_verdict(rec, verdict)
    t = traj["time_s"]
    side = float(traj["slider_side_m"])
    times = rr.TimeColumn("time", duration=t)
    knots = rr.TimeColumn("time", duration=t[:-1])
    for key, source in STATES.items():
        if key not in traj:
            continue
        x, color = traj[key], COLORS[source]
        log_series(rec, f"series/position/{source}", times, x[:2], [f"x {source}", f"y {source}"],
                [color, [c // 2 for c in color]], False)
        log_series(rec, f"series/heading/{source}", times, x[2:3], [source], [color], False)
        if source != "reference":
            log_series(rec, f"series/contact_point/{source}", times, x[3:4], [source], [color],
                    False)
    u = traj["u_plan"]
    log_series(rec, "series/force", knots, u[:2], ["fn", "ft"], [[200, 60, 60], [60, 160, 60]],
            True)
    log_series(rec, "series/slip", knots, u[2:], ["dpy"], [[120, 80, 200]], True)
    for source in ("plan", "plant"):
        names = np.array(MODE_NAMES)[np.asarray(traj[f"mode_{source}"], int)]
        rec.send_columns(f"modes/{source}", indexes=[knots],
                         columns=rr.StateChange.columns(state=list(names)))
    if "x_horizon" in traj:
        grey = [[90, 90, 90]]
        log_series(rec, "series/tracking_error/plant", times,
                   tracking_errors(traj["x_rollout"], traj["x_ref"])[None], ["tracking error"],
                   [COLORS["plant"]], False)
        success = getattr(verdict.task, "success", None)
        if success is not None:  # the episode's final error tolerance
            log_series(rec, "series/tracking_error/final_tolerance", times,
                       np.full((1, len(t)), success.final_error_m), ["final error tolerance"],
                       [[200, 0, 0]], False)
        log_series(rec, "series/command", knots, traj["pusher_velocity_world"], ["vx", "vy"],
                [[200, 60, 60], [60, 160, 60]], True)
        log_series(rec, "series/solve_time", knots, 1e3 * traj["solve_time_s"][None],
                ["solve time"], grey, True)
        log_series(rec, "series/iterations", knots, traj["iterations"][None], ["iterations"],
                grey, True)
        log_series(rec, "series/violation", knots, traj["constraint_violation"][None],
                ["largest constraint violation"], grey, True)
        strips = np.ascontiguousarray(traj["x_horizon"][:, :2].transpose(0, 2, 1))
        rec.send_columns("world/horizon", indexes=[knots],
                         columns=rr.LineStrips2D.columns(strips=strips).partition([1] * len(strips)))
    rec.log("world/reference", rr.LineStrips2D([traj["x_ref"][:2].T],
                                               colors=[COLORS["reference"]]), static=True)
    if "x_plan" in traj:
        rec.log("world/plan", rr.LineStrips2D([traj["x_plan"][:2].T], colors=[COLORS["plan"]]),
                static=True)
    x = traj["x_rollout"]
    rec.log("world/path", rr.LineStrips2D([x[:2].T], colors=[COLORS["plant"]]), static=True)
    (x0, _), (y0, _) = bounds(traj, 0.5 * side)  # the bar at the lower left
    rec.log("world/scale", rr.LineStrips2D([[[x0, y0], [x0 + SCALE_BAR_M, y0]]],
                                           colors=[[0, 0, 0]], labels=[f"{SCALE_BAR_M:g} m"]),
            static=True)
    c, s = np.cos(x[2]), np.sin(x[2])
    tips = x[:2] + np.vstack([c * (-side / 2) - s * x[3], s * (-side / 2) + c * x[3]])
    outlines = np.array([footprint(x[:, k], side) for k in range(len(t))])  # (T, 5, 2)
    rec.send_columns("world/slider", indexes=[times],
                     columns=rr.LineStrips2D.columns(strips=outlines).partition([1] * len(t)))
    rec.send_columns("world/pusher", indexes=[times],
                     columns=rr.Points2D.columns(
                         positions=tips.T, radii=np.full(len(t), PUSHER_RADIUS_M),
                         colors=np.tile([220, 40, 40], (len(t), 1))).partition([1] * len(t)))
    nk = u.shape[1]  # forces act over the knots' steps
    force = FORCE_SCALE_M_PER_N * np.vstack([c[:nk] * u[0] - s[:nk] * u[1],
                                             s[:nk] * u[0] + c[:nk] * u[1]])
    rec.send_columns("world/force", indexes=[knots],
                     columns=rr.Arrows2D.columns(origins=tips[:, :nk].T,
                                                 vectors=force.T).partition([1] * nk))
    rec.disconnect()  # flushes
