"""Target trajectories for pusher-slider tracking (the YAML's `task.reference`): poses over time
and nominal inputs.

Four kinds: a straight line, an eight of two circles, a circle, and a path through waypoints
read from a CSV file (columns x_m, y_m, world frame), followed at a constant speed.

Poses are world-frame [x, y, theta, py] with py = 0 (central push). The nominal inputs are a
central sticking push: fn drives the body along, and the tangential force ft = -omega / (a3 a/2)
gives the moment that turns it at the path's rate omega. That ft also slides the body sideways
at a1 ft, so the body's velocity is turned from its heading by the sideslip angle
beta = atan2(a1 ft, a1 fn) (about 0.17 rad on a 0.15 m circle for the 0.09 m slider, whatever
the speed). A reference's `heading` says which pose goes with that push:
- `tangent` (default, the paper's references): the heading along the path and fn = v / a1; the
  poses and the inputs disagree by the sideslip (a turning body pushed so drifts outwards);
- `sticking`: the heading turned by -beta and fn = sqrt(v^2 - (a1 ft)^2) / a1, so the push moves
  the body's centre along the path at speed v exactly: poses and inputs are one trajectory of
  the model (where the turn reverses, as in the middle of the eight, the heading jumps by 2 beta).
On a line both are the same.
"""
from __future__ import annotations

import math
from functools import lru_cache
from pathlib import Path
from typing import Annotated, Literal, Union, get_args

import numpy as np
from pydantic import Field

from formulations.pusher_slider.model import SliderParams
from common.schema import Strict
from pipeline.data_files import DataFile, data_path


AfterEnd = Literal["hold", "continue"]


class EndedReference(Strict):
    """What a reference is past its end, where a horizon's last knots reach before the trial
    ends: `hold`, its last pose with zero inputs (the block is to stop there); `continue`, the
    motion carried on at its speed (a line or path along its last heading, a circle or eight
    around), so no knot of a horizon is at rest. The trial ends at the end either way."""

    after_end: AfterEnd = "hold"


class LineReference(EndedReference):
    """Straight line along world +x from the origin, heading 0 (m, m/s)."""

    kind: Literal["line"]
    length_m: float = Field(gt=0)
    speed_mps: float = Field(gt=0)


Heading = Literal["tangent", "sticking"]
HEADINGS = get_args(Heading)


class TurningReference(EndedReference):
    """A reference that turns: which heading goes with its central push (module docstring)."""

    heading: Heading = Field(
        "tangent", description="tangent: along the path (the paper's); sticking: turned by the "
                               "central push's sideslip so poses and nominal inputs agree")


class EightReference(TurningReference):
    """Two tangent circles of `radius_m` forming an eight, `laps` times at a uniform angular
    velocity (rad/s); the heading follows the path."""

    kind: Literal["eight"]
    radius_m: float = Field(gt=0)
    laps: int = Field(gt=0)
    angular_velocity_radps: float = Field(gt=0)


class CircleReference(TurningReference):
    """A circle of `radius_m`, counter-clockwise about (0, R) from the origin heading +x, `laps`
    times at a uniform angular velocity (rad/s)."""

    kind: Literal["circle"]
    radius_m: float = Field(gt=0)
    laps: int = Field(gt=0)
    angular_velocity_radps: float = Field(gt=0)


class PathReference(TurningReference):
    """Waypoints from a CSV file (header x_m,y_m; world frame, m), followed at `speed_mps`
    with the heading along the path; `file` is relative to the experiment file's folder."""

    kind: Literal["path"]
    file: DataFile
    speed_mps: float = Field(gt=0)


Reference = Annotated[Union[LineReference, EightReference, CircleReference, PathReference],
                      Field(discriminator="kind")]


def line_pose(t: np.ndarray, length: float, speed: float) -> np.ndarray:
    """(4, T) poses along +x at `speed` m/s, held at the end of `length` m (inf: never)."""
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


MAX_TURN_DEG = 120.0  # sharper turns at one waypoint are refused: the heading there is the
                     # mean of its two segments', at right angles to both for a reversal


@lru_cache(maxsize=16)
def _waypoints(path: Path, mtime_ns: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Arc length (K,), positions (2, K) and unwrapped heading (K,) of a waypoint file (a
    header naming x_m and y_m, comma-separated, UTF-8 with or without a BOM, any line ends);
    the heading at a waypoint is the mean direction of its two segments. Errors name the
    file and the row (1 is the header)."""
    try:
        lines = path.read_bytes().decode("utf-8-sig").splitlines()
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    rows = [(n, line) for n, line in enumerate(lines, start=1) if line.strip()]
    if not rows:
        raise ValueError(f"{path}: empty; expected a header naming x_m,y_m and waypoints")
    n0, header = rows[0]
    if ";" in header and "," not in header:
        raise ValueError(f"{path}: row {n0}: columns separated by ';'; expected ',' "
                         f"(a header such as x_m,y_m)")
    names = [h.strip() for h in header.split(",")]
    if not {"x_m", "y_m"} <= set(names):
        raise ValueError(f"{path}: row {n0}: expected a header naming columns x_m and y_m, "
                         f"got {header.strip()!r}")
    ix, iy = names.index("x_m"), names.index("y_m")
    points, numbers = [], []
    for n, line in rows[1:]:
        cells = [c.strip() for c in line.split(",")]
        try:
            x, y = float(cells[ix]), float(cells[iy])
        except (IndexError, ValueError):
            raise ValueError(f"{path}: row {n}: expected numbers under x_m and y_m, got "
                             f"{line.strip()!r}") from None
        if not (math.isfinite(x) and math.isfinite(y)):
            raise ValueError(f"{path}: row {n}: a waypoint that is not finite ({line.strip()!r})")
        points.append((x, y))
        numbers.append(n)
    if len(points) < 2:
        raise ValueError(f"{path}: {len(points)} waypoint(s); expected at least two")
    xy = np.array(points).T
    seg = np.diff(xy, axis=1)
    length = np.hypot(*seg)
    for k in np.flatnonzero(length <= 0):
        raise ValueError(f"{path}: rows {numbers[k]} and {numbers[k + 1]}: the same point twice "
                         f"in a row")
    seg_heading = np.unwrap(np.arctan2(seg[1], seg[0]))
    turn = np.degrees(np.abs(np.diff(seg_heading)))
    for k in np.flatnonzero(turn > MAX_TURN_DEG):
        raise ValueError(f"{path}: row {numbers[k + 1]}: the path turns by {turn[k]:.0f} deg "
                         f"there; at most {MAX_TURN_DEG:.0f} deg a waypoint (a reversal leaves "
                         f"no heading to push along)")
    heading = np.r_[seg_heading[0], 0.5 * (seg_heading[:-1] + seg_heading[1:]), seg_heading[-1]]
    return np.r_[0.0, np.cumsum(length)], xy, heading


def waypoints(path: str | Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """`_waypoints` of the file as it is now (re-read when it changes)."""
    path = Path(path)
    return _waypoints(path, path.stat().st_mtime_ns)


def path_pose(t: np.ndarray, path: str | Path, speed: float,
              after_end: str = "hold") -> tuple[np.ndarray, np.ndarray]:
    """(4, T) poses along a waypoint path at `speed` m/s, heading interpolated along the arc
    length, and the turn rate (T,) in rad/s; past the path's end held (`after_end` hold) or
    carried on straight along its last heading (continue)."""
    s_k, xy, heading = waypoints(path)
    travelled = speed * np.asarray(t, float)
    s = np.minimum(travelled, s_k[-1])
    seg = np.clip(np.searchsorted(s_k, s, side="right") - 1, 0, s_k.size - 2)
    moving = travelled < s_k[-1]
    omega = np.where(moving, speed * np.diff(heading)[seg] / np.diff(s_k)[seg], 0.0)
    beyond = travelled - s if after_end == "continue" else np.zeros_like(s)
    return np.vstack([np.interp(s, s_k, xy[0]) + beyond * math.cos(heading[-1]),
                      np.interp(s, s_k, xy[1]) + beyond * math.sin(heading[-1]),
                      np.interp(s, s_k, heading), np.zeros_like(s)]), omega


def central_push(v: np.ndarray, omega: np.ndarray, p: SliderParams,
                 heading: str = "tangent") -> tuple[np.ndarray, np.ndarray]:
    """Heading offset from the path's tangent (T,) rad and inputs (3, T) [fn N, ft N, dpy m/s]
    of the central sticking push that turns the body at `omega` rad/s while its centre moves at
    `v` m/s along the path, for reference heading `heading` (module docstring)."""
    a1, a2, a3 = p.a_ls
    v, omega = np.asarray(v, float), np.asarray(omega, float)
    ft = -omega / (a3 * 0.5 * p.side)  # the moment -a/2 ft at py = 0
    if heading == "tangent":
        return np.zeros_like(v), np.vstack([v / a1, ft, np.zeros_like(v)])
    if heading != "sticking":
        raise ValueError(f"unknown reference heading {heading!r}; known: {', '.join(HEADINGS)}")
    slip = a2 * ft  # the body's sideways speed, m/s
    forward = np.sqrt(np.maximum(v ** 2 - slip ** 2, 0.0))
    return -np.arctan2(slip, forward), np.vstack([forward / a1, ft, np.zeros_like(v)])


def check_sticking(cfg, p: SliderParams) -> None:
    """A `sticking` reference's push stays inside the pusher's friction cone and its sideslip
    below the path's speed (ValueError naming task.reference.heading otherwise)."""
    if getattr(cfg, "heading", "tangent") != "sticking":
        return
    t = np.linspace(0.0, duration(cfg), 2001)[:-1]
    _, v, omega = _motion(cfg, t)
    u = central_push(v, omega, p, "sticking")[1]
    slip = p.a_ls[1] * u[1]  # the body's sideways speed, m/s
    bad = (np.abs(slip) >= v) | (np.abs(u[1]) > p.mu_pusher * u[0])
    if bad.any():
        i = int(np.argmax(bad))
        raise ValueError(f"task.reference.heading: sticking needs a central push inside the "
                         f"friction cone (|ft| <= {p.mu_pusher} fn) with a sideslip below the "
                         f"speed; at t = {t[i]:.2f} s the turn rate {omega[i]:.3f} rad/s at "
                         f"{v[i]:.3f} m/s needs ft = {u[1, i]:.3f} N for fn = {u[0, i]:.3f} N")


def _motion(cfg, times: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The reference's poses along the path (4, T), heading tangent, its speed (T,) m/s and its
    turn rate (T,) rad/s at `times` (s); speed and turn rate zero at rest (past the end, unless
    it continues: `after_end`)."""
    carry_on = cfg.after_end == "continue"
    moving = (times < duration(cfg)) | carry_on
    if cfg.kind == "line":
        return (line_pose(times, math.inf if carry_on else cfg.length_m, cfg.speed_mps),
                np.where(moving, cfg.speed_mps, 0.0), np.zeros_like(times))
    if cfg.kind == "path":
        poses, omega = path_pose(times, data_path(cfg.file), cfg.speed_mps, cfg.after_end)
        return poses, np.where(moving, cfg.speed_mps, 0.0), omega
    if cfg.kind not in ("eight", "circle"):
        raise ValueError(f"unknown reference kind {cfg.kind!r}")
    w = cfg.angular_velocity_radps
    held = times if carry_on else np.minimum(times, duration(cfg))
    if cfg.kind == "circle":
        poses, sign = circle_pose(held, cfg.radius_m, w), 1.0
    else:
        poses = eight_pose(held, cfg.radius_m, w)
        sign = np.where(np.mod(times, 4 * math.pi / w) < 2 * math.pi / w, 1.0, -1.0)
    return poses, np.where(moving, w * cfg.radius_m, 0.0), np.where(moving, sign * w, 0.0)


def reference(cfg, times: np.ndarray, p: SliderParams) -> tuple[np.ndarray, np.ndarray]:
    """Poses (4, T) and nominal inputs (3, T) of reference `cfg` at `times` (s)."""
    poses, v, omega = _motion(cfg, np.asarray(times, float))
    offset, inputs = central_push(v, omega, p, getattr(cfg, "heading", "tangent"))
    poses[2] += offset
    return poses, inputs


def duration(cfg) -> float:
    """How long the reference moves (s)."""
    if cfg.kind == "line":
        return cfg.length_m / cfg.speed_mps
    if cfg.kind == "path":
        return float(waypoints(data_path(cfg.file))[0][-1]) / cfg.speed_mps
    if cfg.kind == "circle":
        return cfg.laps * 2 * math.pi / cfg.angular_velocity_radps
    return cfg.laps * 4 * math.pi / cfg.angular_velocity_radps
