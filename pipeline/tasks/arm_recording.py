"""Rerun recordings of an arm pushing plan, with a default blueprint.

Entities (scene frame = the robot's base frame, z up, m; seconds on the timeline `time`):
- verdict: the trial's verdict (pipeline.recording.Verdict) with the knots where each plan
  check fails;
- world/arm (the link frames' origins joined, then the tip), world/tip (the tip sphere),
  world/box (the cube), world/force/<pair> (the force of the tip on the box at the pair's
  point, scaled per recording so the largest is 8 cm long; the scale is in the arrows'
  label), world/goal (the goal: the box's footprint there), per knot; world/replay/arm and
  world/replay/box the MuJoCo replay where the trial has one;
- series/box/position (x, y; m) or series/box/angle (rad), with the goal's tolerance band,
  and series/box/speed (m/s or rad/s), per knot, plan, replay and closed loop where the trial
  has them; series/gap (m, per pair,
  with the contact tolerance) per knot;
- series/torque (N m, one line per joint), series/contact_force (N: the tip's total force on
  the box, the plan's, and the replay's and the closed loop's mean over the step),
  series/normal_force and
  series/tangential_force (N, one line per pair), series/active (per pair, 1 while it
  carries force; pairs/<pair> the same as a state timeline, active or inactive),
  series/slack (the largest of the pairs' and of the friction law's, with their tolerance)
  and series/complementarity (the largest phi fn, m N, with its tolerance), per step: a step's
  value is stamped at its start and held over it; series/trigger (n^T d per pair, m: the
  activation (5) trigger, the pair's inward normal against the way to the goal; translation)
  per knot.
Pairs are named by face (`-x`, a second pair on a face `-x #2`).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from formulations.arm.ur3e import JOINTS
from pipeline.recording import (VERDICT, Verdict, application_id, log_series,
                                log_verdict, series_view)

LONGEST_ARROW_M = 0.08   # the largest force's arrow
PAIR_COLORS = [[220, 60, 60], [60, 160, 60], [60, 90, 220], [200, 140, 30], [150, 60, 200],
               [40, 170, 170], [120, 120, 120], [230, 100, 160]]
PLAN, REPLAY = [230, 140, 30], [40, 110, 220, 110]   # the replay translucent over the plan
CLOSED_LOOP = [60, 170, 90]


def blueprint(rotation: bool, box_xyz: np.ndarray | None = None) -> rrb.Blueprint:
    """The default layout; with the box's start centre `box_xyz` (m, base frame) the 3D view
    opens looking at the arm, the table and the box from the front left, above."""
    box, unit = (("series/box/angle", "rad") if rotation else ("series/box/position", "m"))
    speed = "rad/s" if rotation else "m/s"
    return rrb.Blueprint(rrb.Horizontal(
        rrb.Spatial3DView(origin="world", name="arm and box, base frame (m)",
                          eye_controls=None if box_xyz is None else rrb.EyeControls3D(
                              look_target=0.5 * np.asarray(box_xyz),
                              position=0.5 * np.asarray(box_xyz) + [-0.6, -1.1, 0.7],
                              eye_up=[0.0, 0.0, 1.0])),
        rrb.Vertical(rrb.TextDocumentView(origin=VERDICT, name="verdict"), rrb.Tabs(
            rrb.Vertical(series_view("series/contact_force",
                                     "the tip's force on the box, plan and replay (N)"),
                         series_view("series/normal_force", "normal force (N)"),
                         series_view("series/gap", "gap per pair (m)"),
                         rrb.StateTimelineView(origin="pairs",
                                               name="pair active (carries force) per step"),
                         name="contact"),
            rrb.Vertical(series_view("series/slack", "largest slack (a pair's: m N)"),
                         series_view("series/complementarity",
                                            name="largest phi fn (m N)"),
                         series_view("series/tangential_force",
                                            name="tangential force (N)"),
                         name="checks"),
            rrb.Vertical(series_view(box, f"box {box.rsplit('/', 1)[1]} "
                                                              f"({unit})"),
                         series_view("series/box/speed", f"box speed ({speed})"),
                         name="box"),
            rrb.Vertical(series_view("series/torque", "joint torque (N m)"),
                         name="arm")), row_shares=[1, 3]),
        column_shares=[3, 2]), collapse_panels=True)


def pair_names(faces: list[str]) -> list[str]:
    """Each pair by its face, a repeated face numbered (`-x`, `-x #2`)."""
    seen: dict[str, int] = {}
    out = []
    for face in faces:
        seen[face] = seen.get(face, 0) + 1
        out.append(face if seen[face] == 1 else f"{face} #{seen[face]}")
    return out


def _knot_list(steps: np.ndarray) -> str:
    """'knots 5-7, 9' for the end knots of the steps flagged in `steps` (N,)."""
    knots = list(np.flatnonzero(steps) + 1)
    runs = []
    for k in knots:
        if runs and k == runs[-1][1] + 1:
            runs[-1][1] = k
        else:
            runs.append([k, k])
    out = [f"{a}" if a == b else f"{a}-{b}" for a, b in runs]
    return "knot" + ("s " if len(knots) > 1 else " ") + ", ".join(out)


def friction_slack(traj: dict) -> np.ndarray:
    """The friction law's largest slack per step (N,): one a pair a stage, stored stage by
    stage (0 where the law has none)."""
    n = traj["tau"].shape[1]
    raw = np.asarray(traj.get("friction_slack", np.zeros(0)), float)
    return raw.reshape(n, -1).max(axis=1) if raw.size else np.zeros(n)


def check_knots(traj: dict, success, names: list[str]) -> list[str]:
    """Where each per-step plan check fails (the tolerances of `success`, an ArmSuccess):
    the pairs' and the friction law's slacks, phi fn and force out of contact, by pair
    (`names`)."""
    phi = traj["phi"][:, 1:]
    lines = []
    for family, values in (("pair slack", traj["slack"]),
                           ("friction-law slack", friction_slack(traj))):
        above = values > success.slack_tol
        if above.any():
            lines.append(f"{family} above {success.slack_tol:g} at {_knot_list(above)}")
    for c in range(phi.shape[0]):
        name = names[c]
        force = np.hypot(traj[f"fn_{c}"], np.linalg.norm(traj[f"ft_{c}"], axis=0))
        comp = np.maximum(phi[c], 0.0) * traj[f"fn_{c}"] > success.complementarity_tol
        far = (phi[c] > success.contact_tol_m) & (force > success.force_tol_n)
        if comp.any():
            lines.append(f"{name}: phi fn above {success.complementarity_tol:g} m N at "
                         f"{_knot_list(comp)}")
        if far.any():
            lines.append(f"{name}: force out of contact at {_knot_list(far)}")
    return lines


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


def record_arm(path: Path, recording_id: str, traj: dict[str, np.ndarray],
               verdict: Verdict) -> None:
    """Write a plan's trajectories (time_s, skeleton (T, 3, frames), box_centre (T, 3),
    box_angle (T,), tip_radius_m, box_side_m, q_box, v_box, tau, fn_<c>, ft_<c> (2, N),
    phi (P, T), pair_point (T, 3, P), pair_normal, pair_t1, slack (N,), goal; optionally
    replay_skeleton, replay_box_centre, replay_box_angle, replay_q_box) and its verdict (its
    task's pairs and tolerances) to an .rrd file at `path`."""
    rotation = traj["q_box"].shape[0] == 1
    task = verdict.task
    rec = rr.RecordingStream(application_id("arm_pushing"), recording_id=recording_id)
    rec.save(str(path), default_blueprint=blueprint(rotation, traj["box_centre"][0]))
    n_pairs = traj["pair_point"].shape[2]
    names = (pair_names([p.face for p in task.scene.pairs]) if task is not None
             else [f"pair {c}" for c in range(n_pairs)])
    log_verdict(rec, verdict, check_knots(traj, task.success, names) if task is not None else [])
    t = traj["time_s"]
    times = rr.TimeColumn("time", duration=t)
    steps = rr.TimeColumn("time", duration=t[:-1])  # a step's value, held over the step
    side = float(traj["box_side_m"])
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    _log_table(rec, traj["box_centre"][0], side, rotation)
    _log_bodies(rec, "world", times, traj["skeleton"], traj["box_centre"], traj["box_angle"],
                side, PLAN)
    n = len(t)
    rec.send_columns("world/tip", indexes=[times], columns=rr.Points3D.columns(
        positions=traj["skeleton"][:, :, -1], radii=np.full(n, float(traj["tip_radius_m"])),
        colors=[[220, 40, 40]] * n).partition([1] * n))
    forces = []
    for c in range(n_pairs):
        ft = traj[f"ft_{c}"]
        force = (traj[f"fn_{c}"][:, None] * traj["pair_normal"][1:, :, c]
                 + ft[0][:, None] * traj["pair_t1"][1:, :, c])
        force[:, 2] += ft[1]
        forces.append(force)
    largest = max(float(np.linalg.norm(np.array(forces), axis=-1).max(initial=0.0)), 1e-9)
    scale = LONGEST_ARROW_M / largest                                   # m per N
    for c, force in enumerate(forces):
        rec.send_columns(f"world/force/{_slug(names[c])}", indexes=[steps],
                         columns=rr.Arrows3D.columns(
                             origins=traj["pair_point"][1:, :, c], vectors=scale * force,
                             colors=[PAIR_COLORS[c % len(PAIR_COLORS)]] * (n - 1)
                         ).partition([1] * (n - 1)))
        rec.log(f"world/force/{_slug(names[c])}", rr.Arrows3D.from_fields(
            labels=[f"{names[c]}: {1e2 * scale:.3g} cm per N"]), static=True)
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
    if "closed_loop_v_box" in traj:
        sources.append(("closed_loop", traj["closed_loop_q_box"], traj["closed_loop_v_box"],
                        CLOSED_LOOP))
    goal_tol = (None if task is None else
                task.success.angle_tol_rad if rotation else task.success.position_tol_m)
    if goal_tol is not None:  # the goal and its tolerance band, per coordinate
        band = np.concatenate([[g - goal_tol, g + goal_tol] for g in np.atleast_1d(goal)])
        labels = [f"{axis} goal {side}" for axis in (("angle",) if rotation else ("x", "y"))
                  for side in ("- tol", "+ tol")]
        log_series(rec, f"series/box/{'angle' if rotation else 'position'}/goal", times,
                   np.repeat(band[:, None], n, axis=1), labels, [[200, 0, 0]] * len(labels),
                   False)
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
    fn = np.array([traj[f"fn_{c}"] for c in range(n_pairs)])
    log_series(rec, "series/normal_force", steps, fn, names, colors, True)
    log_series(rec, "series/tangential_force", steps,
               np.array([np.abs(traj[f"ft_{c}"]).sum(axis=0) for c in range(n_pairs)]),
               [f"|ft|_1 {name}" for name in names], colors, True)
    log_series(rec, "series/gap", times, traj["phi"], names, colors, False)
    log_series(rec, "series/contact_force/plan", steps,
               np.linalg.norm(np.sum(forces, axis=0), axis=1)[None], ["plan"], [PLAN], True)
    if "replay_contact_force" in traj:
        log_series(rec, "series/contact_force/replay", steps,
                   np.linalg.norm(traj["replay_contact_force"], axis=0)[None], ["MuJoCo replay"],
                   [REPLAY[:3]], True)
    if "closed_loop_contact_force" in traj:
        log_series(rec, "series/contact_force/closed_loop", steps,
                   np.linalg.norm(traj["closed_loop_contact_force"], axis=0)[None],
                   ["MuJoCo closed loop"], [CLOSED_LOOP], True)
    force = np.hypot(fn, np.array([np.linalg.norm(traj[f"ft_{c}"], axis=0)
                                   for c in range(n_pairs)]))
    grey = [[90, 90, 90]]
    comp = (np.maximum(traj["phi"][:, 1:], 0.0) * fn).max(axis=0)
    log_series(rec, "series/slack/pairs", steps, traj["slack"][None], ["largest pair slack"],
               grey, True)
    log_series(rec, "series/slack/friction", steps, friction_slack(traj)[None],
               ["largest friction-law slack"], [[150, 90, 40]], True)
    if not rotation:
        towards = np.einsum("tic,it->ct", traj["pair_normal"][:, :2, :],
                            traj["goal"][:, None] - traj["q_box"])
        log_series(rec, "series/trigger", times, towards, names, colors, False)
    log_series(rec, "series/complementarity/largest", steps, comp[None],
               ["largest phi fn (m N)"], grey, True)
    if task is not None:
        tols = task.success
        log_series(rec, "series/active", steps, (force > tols.force_tol_n).astype(float),
                   names, colors, True)
        for c, name in enumerate(names):
            rec.send_columns(f"pairs/{_slug(name)}", indexes=[steps],
                             columns=rr.StateChange.columns(state=[
                                 "active" if a else "inactive"
                                 for a in force[c] > tols.force_tol_n]))
        for entity, tol, label in (("series/gap/tolerance", tols.contact_tol_m, "contact tol"),
                                   ("series/slack/tolerance", tols.slack_tol, "slack tol"),
                                   ("series/complementarity/tolerance",
                                    tols.complementarity_tol, "phi fn tol")):
            log_series(rec, entity, times, np.full((1, n), tol), [label], [[200, 0, 0]], False)
    rec.disconnect()


def _log_table(rec, box_start: np.ndarray, side: float, rotation: bool) -> None:
    """The table top (a 1.2 m square around the base and the box, at the box's foot) and, for
    the rotation task, the box's hinge axis (a vertical line through its centre)."""
    top = box_start[2] - side / 2
    centre = [0.5 * box_start[0], 0.5 * box_start[1], top - 0.002]
    rec.log("world/table", rr.Boxes3D(centers=[centre], half_sizes=[[0.6, 0.6, 0.002]],
                                      colors=[[180, 180, 170, 90]], fill_mode="solid"),
            static=True)
    if rotation:
        rec.log("world/hinge", rr.LineStrips3D([[[box_start[0], box_start[1], top],
                                                  [box_start[0], box_start[1], top + 1.5 * side]]],
                                                colors=[[40, 40, 40]], radii=[0.002]),
                static=True)


def _slug(name: str) -> str:
    """An entity path part for a pair's name: `-x #2` -> `minus_x_2`."""
    return (name.replace("-", "minus_").replace("+", "plus_").replace(" #", "_")
            .replace(" ", "_"))

