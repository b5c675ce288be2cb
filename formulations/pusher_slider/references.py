"""Reference trajectories for pusher-slider tracking: poses over time and nominal inputs.

Poses are world-frame [x, y, theta, py] with py = 0 (central push). The nominal input of a
path followed at speed v and turn rate omega by a central sticking push is the force whose twist
is (v, 0, omega): fn = v / a1 and ft from the moment, so that the line's nominal is feasible.
"""
from __future__ import annotations

import math

import numpy as np

from formulations.pusher_slider.model import SliderParams


def line_pose(t: np.ndarray, length: float, speed: float) -> np.ndarray:
    """(4, T) poses along +x at `speed` m/s, held at the end of `length` m."""
    x = np.minimum(speed * np.asarray(t, float), length)
    return np.vstack([x, np.zeros_like(x), np.zeros_like(x), np.zeros_like(x)])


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
    raise ValueError(f"unknown reference kind {cfg.kind!r}")


def duration(cfg) -> float:
    """How long the reference moves (s)."""
    if cfg.kind == "line":
        return cfg.length_m / cfg.speed_mps
    return cfg.laps * 4 * math.pi / cfg.angular_velocity_radps
