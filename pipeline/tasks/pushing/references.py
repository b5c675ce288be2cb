"""Reference trajectories for pusher-slider tracking: poses over time and nominal inputs.

Four kinds: a straight line, an eight of two circles, a circle, and a path through waypoints
read from a CSV file (columns x_m, y_m, world frame), followed at a constant speed.

Poses are world-frame [x, y, theta, py] with py = 0 (central push). The nominal input of a
path followed at speed v and turn rate omega by a central sticking push is the force whose twist
is (v, 0, omega): fn = v / a1 and ft from the moment, so that the line's nominal is feasible.
"""
from __future__ import annotations

import math
from functools import lru_cache
from pathlib import Path
from typing import Annotated, Literal, Union

import numpy as np
from pydantic import Field

from formulations.pusher_slider.model import SliderParams
from formulations.schema import Strict
from pipeline.data_files import DataFile, data_path


class LineReference(Strict):
    """Straight line along world +x from the origin, heading 0 (m, m/s)."""

    kind: Literal["line"]
    length_m: float = Field(gt=0)
    speed_mps: float = Field(gt=0)


class EightReference(Strict):
    """Two tangent circles of `radius_m` forming an eight, `laps` times at a uniform angular
    velocity (rad/s); the heading follows the path."""

    kind: Literal["eight"]
    radius_m: float = Field(gt=0)
    laps: int = Field(gt=0)
    angular_velocity_radps: float = Field(gt=0)


class CircleReference(Strict):
    """A circle of `radius_m`, counter-clockwise about (0, R) from the origin heading +x, `laps`
    times at a uniform angular velocity (rad/s)."""

    kind: Literal["circle"]
    radius_m: float = Field(gt=0)
    laps: int = Field(gt=0)
    angular_velocity_radps: float = Field(gt=0)


class PathReference(Strict):
    """Waypoints from a CSV file (header x_m,y_m; world frame, m), followed at `speed_mps`
    with the heading along the path; `file` is relative to the experiment file's folder."""

    kind: Literal["path"]
    file: DataFile
    speed_mps: float = Field(gt=0)


Reference = Annotated[Union[LineReference, EightReference, CircleReference, PathReference],
                      Field(discriminator="kind")]


def line_pose(t: np.ndarray, length: float, speed: float) -> np.ndarray:
    """(4, T) poses along +x at `speed` m/s, held at the end of `length` m."""
    x = np.minimum(speed * np.asarray(t, float), length)
    return np.vstack([x, np.zeros_like(x), np.zeros_like(x), np.zeros_like(x)])


def circle_pose(t: np.ndarray, radius: float, omega: float) -> np.ndarray:
    """(4, T) poses on a circle counter-clockwise about (0, R) from the origin heading +x."""
    a = omega * np.asarray(t, float)
    return np.vstack([radius * np.sin(a), radius * (1 - np.cos(a)), a, np.zeros_like(a)])


def eight_pose(t: np.ndarray, radius: float, omega: float) -> np.ndarray:
    """(4, T) poses on an eight of two circles (first counter-clockwise about (0, R), then
    clockwise about (0, -R)), starting at the origin heading +x; one lap takes 4 pi / omega."""
    t = np.asarray(t, float)
    period = 2 * math.pi / omega
    phase = np.mod(t, 2 * period)
    first = phase < period
    a = omega * np.where(first, phase, phase - period)
    sign = np.where(first, 1.0, -1.0)
    heading = np.where(first, a, 2 * math.pi - a)  # continuous: 0 -> 2 pi -> 0 per lap
    return np.vstack([radius * np.sin(a), sign * radius * (1 - np.cos(a)), heading,
                      np.zeros_like(a)])


@lru_cache(maxsize=16)
def _waypoints(path: Path, mtime_ns: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Arc length (K,), positions (2, K) and unwrapped heading (K,) of a waypoint file; the
    heading at a waypoint is the mean direction of its two segments."""
    data = np.genfromtxt(path, delimiter=",", names=True)
    if data.dtype.names is None or not {"x_m", "y_m"} <= set(data.dtype.names):
        raise ValueError(f"{path}: expected a CSV header naming columns x_m and y_m")
    xy = np.vstack([np.atleast_1d(data["x_m"]), np.atleast_1d(data["y_m"])])
    seg = np.diff(xy, axis=1)
    length = np.hypot(*seg)
    if xy.shape[1] < 2 or np.any(length <= 0) or not np.all(np.isfinite(xy)):
        raise ValueError(f"{path}: expected at least two finite waypoints, no two consecutive "
                         "ones equal")
    seg_heading = np.unwrap(np.arctan2(seg[1], seg[0]))
    heading = np.r_[seg_heading[0], 0.5 * (seg_heading[:-1] + seg_heading[1:]), seg_heading[-1]]
    return np.r_[0.0, np.cumsum(length)], xy, heading


def waypoints(path: str | Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """`_waypoints` of the file as it is now (re-read when it changes)."""
    path = Path(path)
    return _waypoints(path, path.stat().st_mtime_ns)


def path_pose(t: np.ndarray, path: str | Path, speed: float) -> tuple[np.ndarray, np.ndarray]:
    """(4, T) poses along a waypoint path at `speed` m/s (held at its end), heading
    interpolated along the arc length, and the turn rate (T,) in rad/s."""
    s_k, xy, heading = waypoints(path)
    s = np.minimum(speed * np.asarray(t, float), s_k[-1])
    seg = np.clip(np.searchsorted(s_k, s, side="right") - 1, 0, s_k.size - 2)
    moving = speed * np.asarray(t, float) < s_k[-1]
    omega = np.where(moving, speed * np.diff(heading)[seg] / np.diff(s_k)[seg], 0.0)
    return np.vstack([np.interp(s, s_k, xy[0]), np.interp(s, s_k, xy[1]),
                      np.interp(s, s_k, heading), np.zeros_like(s)]), omega


def sticking_inputs(v: np.ndarray, omega: np.ndarray, p: SliderParams) -> np.ndarray:
    """(3, T) central-push sticking inputs giving body twist (v, 0, omega): fn, ft, dpy = 0."""
    a1, a2, a3 = p.a_ls
    fn = np.asarray(v, float) / a1
    ft = -np.asarray(omega, float) / (a3 * 0.5 * p.side)  # moment -a/2 ft at py = 0
    return np.vstack([fn, ft, np.zeros_like(fn)])


def reference(cfg, times: np.ndarray, p: SliderParams) -> tuple[np.ndarray, np.ndarray]:
    """Poses (4, T) and nominal sticking inputs (3, T) of reference `cfg` at `times` (s)."""
    times = np.asarray(times, float)
    if cfg.kind == "line":
        moving = times < cfg.length_m / cfg.speed_mps
        return (line_pose(times, cfg.length_m, cfg.speed_mps),
                sticking_inputs(np.where(moving, cfg.speed_mps, 0.0), np.zeros_like(times), p))
    if cfg.kind == "eight":
        w = cfg.angular_velocity_radps
        moving = times < duration(cfg)
        sign = np.where(np.mod(times, 4 * math.pi / w) < 2 * math.pi / w, 1.0, -1.0)
        return (eight_pose(np.minimum(times, duration(cfg)), cfg.radius_m, w),
                sticking_inputs(np.where(moving, w * cfg.radius_m, 0.0),
                                np.where(moving, sign * w, 0.0), p))
    if cfg.kind == "circle":
        w = cfg.angular_velocity_radps
        moving = times < duration(cfg)
        return (circle_pose(np.minimum(times, duration(cfg)), cfg.radius_m, w),
                sticking_inputs(np.where(moving, w * cfg.radius_m, 0.0),
                                np.where(moving, w, 0.0), p))
    if cfg.kind == "path":
        poses, omega = path_pose(times, data_path(cfg.file), cfg.speed_mps)
        moving = times < duration(cfg)
        return poses, sticking_inputs(np.where(moving, cfg.speed_mps, 0.0), omega, p)
    raise ValueError(f"unknown reference kind {cfg.kind!r}")


def duration(cfg) -> float:
    """How long the reference moves (s)."""
    if cfg.kind == "line":
        return cfg.length_m / cfg.speed_mps
    if cfg.kind == "path":
        return float(waypoints(data_path(cfg.file))[0][-1]) / cfg.speed_mps
    if cfg.kind == "circle":
        return cfg.laps * 2 * math.pi / cfg.angular_velocity_radps
    return cfg.laps * 4 * math.pi / cfg.angular_velocity_radps
