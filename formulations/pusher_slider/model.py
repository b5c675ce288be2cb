"""Quasi-static pusher-slider model with an ellipsoidal limit surface.

Frames and conventions (Hogan & Rodriguez):
- World frame: planar, x/y in m, theta in rad (counter-clockwise).
- Slider frame: origin at the square's centre, x-axis along the pushed face's inward normal.
  The pusher touches the face x = -a/2 at the point (-a/2, py).
- State x = [x, y, theta, py] (m, m, rad, m).
- Input u = [fn, ft, dpy]: normal and tangential force on the slider in the slider frame (N) and
  the pusher's velocity along the face relative to the slider (m/s).
- Body twist V = A_ls @ [fn, ft, m] with A_ls = diag(2/f_max^2, 2/f_max^2, 2/m_max^2),
  f_max = mu_g m g, m_max = c f_max and c from the uniform-pressure integral over the square.

Every function here uses arithmetic and trigonometry only, so it works on floats, numpy arrays
and CasADi symbols alike (pass `np` or `casadi` as `lib`).
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from pydantic import Field

from common.schema import Strict

GRAVITY = 9.81  # m/s^2
STICK, SLIDE_LEFT, SLIDE_RIGHT, SEPARATE = 0, 1, 2, 3  # contact modes of the pusher on the face
MODE_NAMES = ("stick", "slide left", "slide right", "separate")


def square_pressure_radius(side: float) -> float:
    """Mean distance from the centre of a square of `side` m to its points (m).

    Closed form of (1/A) * integral |r| dA over the square: side * (sqrt(2) + asinh(1)) / 6.
    This is c = m_max / f_max for a uniform pressure distribution.
    """
    return side * (math.sqrt(2.0) + math.asinh(1.0)) / 6.0


class SliderParams(Strict):
    """Physical parameters of the square slider and the point pusher (SI units)."""

    side: float = Field(0.09, gt=0, description="m, square side a")
    mass: float = Field(1.05, gt=0, description="kg")
    mu_ground: float = Field(0.35, gt=0, description="slider-table friction coefficient")
    mu_pusher: float = Field(0.3, gt=0, description="pusher-slider friction coefficient")
    c_m: float | None = Field(None, gt=0, description="m, limit-surface ratio m_max / f_max; "
                              "default: uniform pressure over the square")

    @property
    def f_max(self) -> float:
        """Largest friction force of the support, N."""
        return _limit_surface(self.side, self.mass, self.mu_ground, self.c_m)[0]

    @property
    def c(self) -> float:
        """Limit-surface ratio m_max / f_max, m (uniform pressure unless c_m is given)."""
        return _limit_surface(self.side, self.mass, self.mu_ground, self.c_m)[1]

    @property
    def m_max(self) -> float:
        """Largest friction moment of the support, N m."""
        return _limit_surface(self.side, self.mass, self.mu_ground, self.c_m)[2]

    @property
    def a_ls(self) -> tuple[float, float, float]:
        """Diagonal of the limit-surface matrix A_ls (twist per wrench)."""
        return _limit_surface(self.side, self.mass, self.mu_ground, self.c_m)[3]


@lru_cache(maxsize=64)
def _limit_surface(side: float, mass: float, mu_ground: float, c_m: float | None):
    """(f_max, c, m_max, A_ls diagonal) of a parameter set, computed once per set of values (the
    exact plant asks for A_ls at every evaluation; keyed by values, so a copy with other values
    never sees stale ones)."""
    f_max = mu_ground * mass * GRAVITY
    c = square_pressure_radius(side) if c_m is None else c_m
    m_max = c * f_max
    return f_max, c, m_max, (2.0 / f_max**2, 2.0 / f_max**2, 2.0 / m_max**2)


def body_twist(fn, ft, py, p: SliderParams):
    """Slider twist (vx, vy, omega) in the slider frame (m/s, m/s, rad/s) for a contact force.

    The moment about the centre of a force (fn, ft) at (-a/2, py) is -py fn - (a/2) ft.
    """
    a1, a2, a3 = p.a_ls
    moment = -py * fn - 0.5 * p.side * ft
    return a1 * fn, a2 * ft, a3 * moment


def dynamics(x, u, p: SliderParams, lib):
    """State derivative dx/dt = f(x, u) as a list [dx, dy, dtheta, dpy] (world frame)."""
    theta, py = x[2], x[3]
    fn, ft, dpy = u[0], u[1], u[2]
    vx, vy, om = body_twist(fn, ft, py, p)
    c, s = lib.cos(theta), lib.sin(theta)
    return [c * vx - s * vy, s * vx + c * vy, om, dpy]


def pusher_velocity_world(x, u, p: SliderParams, lib):
    """World-frame velocity of the pusher tip (m/s) implied by state x and input u.

    The pusher moves with the slider's material contact point plus its slip dpy along the face:
    v_body = (vx - omega py, vy - omega a/2 + dpy), rotated into the world frame.
    """
    theta, py = x[2], x[3]
    fn, ft, dpy = u[0], u[1], u[2]
    vx, vy, om = body_twist(fn, ft, py, p)
    bx = vx - om * py
    by = vy - om * 0.5 * p.side + dpy
    c, s = lib.cos(theta), lib.sin(theta)
    return c * bx - s * by, s * bx + c * by


def pusher_position_world(x, p: SliderParams, lib):
    """World-frame position of the pusher tip (m) for state x."""
    theta, py = x[2], x[3]
    c, s = lib.cos(theta), lib.sin(theta)
    bx, by = -0.5 * p.side, py
    return x[0] + c * bx - s * by, x[1] + s * bx + c * by


def slip_modes(dpy: np.ndarray, slip_threshold: float) -> np.ndarray:
    """Contact mode per step from a face velocity dpy (m/s): sliding only above the threshold."""
    return np.where(dpy > slip_threshold, SLIDE_LEFT, np.where(dpy < -slip_threshold,
                                                               SLIDE_RIGHT, STICK))


def footprint(pose: np.ndarray, side: float) -> np.ndarray:
    """Closed outline (5, 2), world frame (m), of a square slider of `side` (m) at pose
    (x m, y m, theta rad)."""
    h = side / 2
    corners = np.array([[-h, -h], [h, -h], [h, h], [-h, h], [-h, -h]])
    c, s = np.cos(pose[2]), np.sin(pose[2])
    return corners @ np.array([[c, s], [-s, c]]) + pose[:2]
