"""Exact quasi-static plant: motion-cone mode decision and integration of the true motion.

The plant takes a world-frame pusher velocity held over a step. At every evaluation it decides,
from the motion cone of the point contact, whether the pusher sticks, slides along the face or
separates, and integrates the resulting motion with RK4 substeps. It is independent of every
planner: plans are judged by rolling them out here, never by the solver's status alone.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from formulations.pusher_slider.model import SliderParams

STICK, SLIDE_LEFT, SLIDE_RIGHT, SEPARATE = 0, 1, 2, 3
MODE_NAMES = {STICK: "stick", SLIDE_LEFT: "slide_left", SLIDE_RIGHT: "slide_right", SEPARATE: "separate"}


@dataclass(frozen=True)
class ContactSolution:
    """Mode and contact quantities for one pusher velocity (slider frame, SI units)."""

    mode: int
    fn: float
    ft: float
    dpy: float


def contact_stiffness(py: float, p: SliderParams) -> np.ndarray:
    """K = J A_ls J^T: contact-point velocity (slider frame) per contact force, m/s per N."""
    a1, a2, a3 = p.a_ls
    half = 0.5 * p.side
    return np.array([[a1 + a3 * py * py, a3 * py * half], [a3 * py * half, a2 + a3 * half * half]])


def solve_contact(v_body: np.ndarray, py: float, p: SliderParams) -> ContactSolution:
    """Mode and force for a pusher velocity `v_body` (slider frame, m/s) at face coordinate py.

    Sticking if the force that moves the contact point with the pusher lies inside the friction
    cone; otherwise the pusher slides on a cone edge (ft = +mu fn when it slides to +y, 'left').
    A pusher moving away from the face (or along it without pushing) separates.
    """
    if v_body[0] <= 0.0:
        return ContactSolution(SEPARATE, 0.0, 0.0, float(v_body[1]))
    k = contact_stiffness(py, p)
    fn, ft = np.linalg.solve(k, v_body)
    mu = p.mu_pusher
    if fn > 0.0 and abs(ft) <= mu * fn:
        return ContactSolution(STICK, float(fn), float(ft), 0.0)
    for sign, mode in ((1.0, SLIDE_LEFT), (-1.0, SLIDE_RIGHT)):
        edge = np.array([1.0, sign * mu])
        kf = k @ edge
        fn_s = v_body[0] / kf[0]
        dpy = v_body[1] - fn_s * kf[1]
        if fn_s > 0.0 and sign * dpy >= 0.0:
            return ContactSolution(mode, float(fn_s), float(sign * mu * fn_s), float(dpy))
    raise ArithmeticError(f"no consistent contact mode for v_body={v_body}, py={py}")


class ExactPlant:
    """Quasi-static pusher-slider plant driven by world-frame pusher velocities.

    The state is [x, y, theta, py] plus the pusher's gap to the face (m, 0 when touching).
    """

    def __init__(self, params: SliderParams, substep: float = 0.005):
        self.params = params
        self.substep = substep

    def _field(self, x: np.ndarray, gap: float, v_world: np.ndarray):
        c, s = np.cos(x[2]), np.sin(x[2])
        v_body = np.array([c * v_world[0] + s * v_world[1], -s * v_world[0] + c * v_world[1]])
        if gap > 0.0:
            return np.array([0.0, 0.0, 0.0, v_body[1]]), -v_body[0], SEPARATE
        sol = solve_contact(v_body, float(x[3]), self.params)
        if sol.mode == SEPARATE:
            return np.array([0.0, 0.0, 0.0, sol.dpy]), -v_body[0], SEPARATE
        a1, a2, a3 = self.params.a_ls
        moment = -x[3] * sol.fn - 0.5 * self.params.side * sol.ft
        vx, vy, om = a1 * sol.fn, a2 * sol.ft, a3 * moment
        dx = np.array([c * vx - s * vy, s * vx + c * vy, om, sol.dpy])
        return dx, 0.0, sol.mode

    def step(self, x: np.ndarray, gap: float, v_world: np.ndarray, duration: float):
        """Hold `v_world` (m/s) for `duration` s; returns (x, gap, modes seen per substep)."""
        n = max(1, int(np.ceil(duration / self.substep - 1e-9)))
        dt = duration / n
        x = np.asarray(x, dtype=float).copy()
        modes = []
        for _ in range(n):
            k1, g1, mode = self._field(x, gap, v_world)
            k2, g2, _ = self._field(x + 0.5 * dt * k1, max(gap + 0.5 * dt * g1, 0.0), v_world)
            k3, g3, _ = self._field(x + 0.5 * dt * k2, max(gap + 0.5 * dt * g2, 0.0), v_world)
            k4, g4, _ = self._field(x + dt * k3, max(gap + dt * g3, 0.0), v_world)
            x = x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
            gap = max(gap + dt / 6.0 * (g1 + 2 * g2 + 2 * g3 + g4), 0.0)
            modes.append(mode)
        return x, gap, modes


def dominant_mode(modes: list[int]) -> int:
    """The mode taken over most of a step's substeps."""
    return int(np.bincount(modes, minlength=4).argmax())
