"""Tracking metrics of a pushing episode, shared by the simulated episodes, the hardware stage,
the figures and the benchmark: errors against the reference (world frame, m and rad), what each
control step's plan predicted one period ahead, and the control steps' solve times."""
from __future__ import annotations

import numpy as np


def control_step_times(trajectories: dict) -> np.ndarray:
    """Solve wall times (s) of an episode's control steps, the initial solve left out."""
    return trajectories["solve_time_s"][~trajectories["initial_solve"]]


def tracking_errors(states: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """Position error (m) per sample of states (4, T) against reference poses (4, T)."""
    return np.hypot(*(states[:2] - ref[:2]))


def track_errors(position: np.ndarray, ref_pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Signed position errors (m) in the reference's path frame, per sample: across the path,
    positive toward the inside of the reference's turn (to the left of travel where it runs
    straight), and along it, positive ahead. position (2, T) and ref_pose (3+, T) in the world
    frame, the reference's heading being its direction of travel, sampled uniformly in time."""
    e = position - ref_pose[:2]
    c, s = np.cos(ref_pose[2]), np.sin(ref_pose[2])
    turn = np.sign(np.gradient(np.unwrap(ref_pose[2]))) if ref_pose.shape[1] > 1 else np.ones(1)
    turn[turn == 0] = 1.0
    return turn * (c * e[1] - s * e[0]), c * e[0] + s * e[1]


def predicted_positions(horizons: np.ndarray, h: float, dt: float) -> np.ndarray:
    """Slider position (2, steps) that each control step's plan predicts one control period
    `dt` (s) ahead, interpolated linearly between its knots h (s) apart; world frame, m."""
    j = dt / h
    lo = int(np.floor(j))
    w = j - lo
    return ((1 - w) * horizons[:, :2, lo] + w * horizons[:, :2, min(lo + 1, horizons.shape[2] - 1)]).T


def tracking_metrics(states: np.ndarray, ref: np.ndarray, final_ref: np.ndarray) -> dict:
    """Episode metrics of states (4, T) against reference poses (4, T) at the same times and
    the reference's final pose (4,): mean and largest error, signed cross- and along-track
    means, final error, mean orientation error."""
    err = tracking_errors(states, ref)
    cross, along = track_errors(states[:2], ref)
    ang = np.abs(np.arctan2(np.sin(states[2] - ref[2]), np.cos(states[2] - ref[2])))
    return {"tracking_error_mean_m": float(err.mean()), "tracking_error_max_m": float(err.max()),
            "cross_track_error_mean_m": float(cross.mean()),
            "along_track_error_mean_m": float(along.mean()),
            "final_error_m": float(np.hypot(*(states[:2, -1] - final_ref[:2]))),
            "orientation_error_mean_rad": float(ang.mean())}
