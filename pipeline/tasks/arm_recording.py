"""Rerun recordings of an arm pushing plan, with a default blueprint.

Entities (scene frame = the robot's base frame, z up, m; seconds on the timeline `time`):
- world/arm (the link frames' origins joined, then the tip), world/tip (the tip sphere),
  world/box (the cube), world/force/<pair> (the force of the tip on the box at the pair's
  point, 0.01 m per N), world/goal (the goal: the box's footprint there), per knot;
  world/replay/arm and world/replay/box the MuJoCo replay where the trial has one;
- series/box/position (x, y; m) or series/box/angle (rad), series/box/speed, per knot, plan and
  replay; series/torque (N m, one line per joint), series/normal_force and
  series/tangential_force (N, one line per pair), series/slack, per step.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from formulations.arm.ur3e import JOINTS
from pipeline.recording import log_series

FORCE_SCALE_M_PER_N = 0.01
PAIR_COLORS = [[220, 60, 60], [60, 160, 60], [60, 90, 220], [200, 140, 30], [150, 60, 200],
               [40, 170, 170], [120, 120, 120], [230, 100, 160]]
PLAN, REPLAY = [230, 140, 30], [40, 110, 220]


def blueprint(rotation: bool) -> rrb.Blueprint:
    box = "series/box/angle" if rotation else "series/box/position"
    return rrb.Blueprint(rrb.Horizontal(
        rrb.Spatial3DView(origin="world", name="arm and box, base frame (m)"),
        rrb.Tabs(
            rrb.Vertical(rrb.TimeSeriesView(origin=box, name="box " + box.rsplit("/", 1)[1]),
                         rrb.TimeSeriesView(origin="series/box/speed", name="box speed"),
                         name="box"),
            rrb.Vertical(rrb.TimeSeriesView(origin="series/normal_force", name="normal force (N)"),
                         rrb.TimeSeriesView(origin="series/tangential_force",
                                            name="tangential force (N)"),
                         rrb.TimeSeriesView(origin="series/slack", name="largest slack"),
                         name="contact"),
            rrb.Vertical(rrb.TimeSeriesView(origin="series/torque", name="joint torque (N m)"),
                         name="arm")),
        column_shares=[3, 2]), collapse_panels=True)


def _quaternions_z(angle: np.ndarray) -> np.ndarray:
    """xyzw quaternions of turns by `angle` (rad) about z."""
    return np.stack([np.zeros_like(angle), np.zeros_like(angle), np.sin(angle / 2),
                     np.cos(angle / 2)], axis=1)


def _log_bodies(rec, prefix: str, times, skeleton: np.ndarray, centres: np.ndarray,
                angles: np.ndarray, side: float, color) -> None:
    """The arm (skeleton (T, 3, frames)) and the box (centres (T, 3), angles (T,)) over time."""
    n = len(centres)
    strips = np.ascontiguousarray(skeleton.transpose(0, 2, 1))
    rec.send_columns(f"{prefix}/arm", indexes=[times],
                     columns=rr.LineStrips3D.columns(strips=strips, colors=[color] * n,
                                                     radii=[0.01] * n).partition([1] * n))
    rec.send_columns(f"{prefix}/box", indexes=[times], columns=rr.Boxes3D.columns(
        centers=centres, half_sizes=np.full((n, 3), side / 2),
        quaternions=_quaternions_z(angles), colors=[color] * n).partition([1] * n))


def record_arm(path: Path, recording_id: str, traj: dict[str, np.ndarray]) -> None:
    """Write a plan's trajectories (time_s, skeleton (T, 3, frames), box_centre (T, 3),
    box_angle (T,), tip_radius_m, box_side_m, q_box, v_box, tau, fn_<c>, ft_<c> (2, N),
    pair_point (T, 3, P), pair_normal, pair_t1, slack (N,), goal; optionally replay_skeleton,
    replay_box_centre, replay_box_angle, replay_q_box) to an .rrd file at `path`."""
    rotation = traj["q_box"].shape[0] == 1
    rec = rr.RecordingStream("stc_cip", recording_id=recording_id)
    rec.save(str(path), default_blueprint=blueprint(rotation))
    t = traj["time_s"]
    times = rr.TimeColumn("time", duration=t)
    steps = rr.TimeColumn("time", duration=t[1:])  # a step's forces act at its end knot
    side = float(traj["box_side_m"])
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    _log_bodies(rec, "world", times, traj["skeleton"], traj["box_centre"], traj["box_angle"],
                side, PLAN)
    n = len(t)
    rec.send_columns("world/tip", indexes=[times], columns=rr.Points3D.columns(
        positions=traj["skeleton"][:, :, -1], radii=np.full(n, float(traj["tip_radius_m"])),
        colors=[[220, 40, 40]] * n).partition([1] * n))
    n_pairs = traj["pair_point"].shape[2]
    for c in range(n_pairs):
        ft = traj[f"ft_{c}"]
        force = (traj[f"fn_{c}"][:, None] * traj["pair_normal"][1:, :, c]
                 + ft[0][:, None] * traj["pair_t1"][1:, :, c])
        force[:, 2] += ft[1]
        rec.send_columns(f"world/force/pair_{c}", indexes=[steps], columns=rr.Arrows3D.columns(
            origins=traj["pair_point"][1:, :, c], vectors=FORCE_SCALE_M_PER_N * force,
            colors=[PAIR_COLORS[c % len(PAIR_COLORS)]] * (n - 1)).partition([1] * (n - 1)))
    goal = traj["goal"]
    goal_centre = (np.r_[goal, traj["box_centre"][0, 2]] if not rotation
                   else traj["box_centre"][0])
    rec.log("world/goal", rr.Boxes3D(centers=[goal_centre], half_sizes=[[side / 2] * 3],
                                     quaternions=_quaternions_z(np.array([goal[0] if rotation
                                                                          else 0.0])),
                                     colors=[[150, 150, 150, 80]]), static=True)
    sources = [("plan", traj["q_box"], traj["v_box"], PLAN)]
    if "replay_skeleton" in traj:
        _log_bodies(rec, "world/replay", times, traj["replay_skeleton"],
                    traj["replay_box_centre"], traj["replay_box_angle"], side, REPLAY)
        sources.append(("replay", traj["replay_q_box"], traj["replay_v_box"], REPLAY))
    for name, q_box, v_box, color in sources:
        if rotation:
            log_series(rec, f"series/box/angle/{name}", times, q_box, [name], [color], False)
        else:
            log_series(rec, f"series/box/position/{name}", times, q_box, [f"x {name}", f"y {name}"],
                    [color, [c // 2 for c in color]], False)
        log_series(rec, f"series/box/speed/{name}", times, np.linalg.norm(v_box, axis=0)[None],
                [name], [color], False)
    log_series(rec, "series/torque", steps, traj["tau"], list(JOINTS),
            PAIR_COLORS[:len(JOINTS)], True)
    colors = [PAIR_COLORS[c % len(PAIR_COLORS)] for c in range(n_pairs)]
    names = [f"pair {c}" for c in range(n_pairs)]
    log_series(rec, "series/normal_force", steps, np.array([traj[f"fn_{c}"] for c in range(n_pairs)]),
            names, colors, True)
    log_series(rec, "series/tangential_force", steps,
            np.array([np.abs(traj[f"ft_{c}"]).sum(axis=0) for c in range(n_pairs)]),
            [f"|ft|_1 {name}" for name in names], colors, True)
    log_series(rec, "series/slack", steps, traj["slack"][None], ["largest slack"], [[90, 90, 90]],
            True)
    rec.disconnect()

