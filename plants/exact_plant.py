"""Exact quasi-static plant (`plant: {kind: motion_cone}`): motion-cone mode decision and
integration of the true motion.

The plant takes a world-frame pusher velocity held over a step. At every evaluation it decides,
from the motion cone of the point contact, whether the pusher sticks, slides along the face or
separates, and integrates the resulting motion with RK4 substeps. It is independent of every
planner: plans are judged by rolling them out here, never by the solver's status alone. A
step's mode is 'separate' if the pusher left the face for most of it, else it is read from the
mean slip over the step with the same threshold as a plan's modes, so sticking on the cone's
edge is not called sliding for a slip of micrometres.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from pydantic import Field

from formulations.pusher_slider.model import (SEPARATE, SLIDE_LEFT, SLIDE_RIGHT, STICK,
                                              SliderParams, slip_modes)
from common.schema import Strict
from plants.base import SimulatedPlant
from plants.registry import PLANTS, PlantKind

CONE_EDGE_TOL = 1e-9  # relative: a force on the cone's edge up to rounding still sticks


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


def solve_contact(v_body, py: float, p: SliderParams) -> ContactSolution:
    """Mode and force for a pusher velocity `v_body` (slider frame, m/s) at face coordinate py.

    Sticking if the force that moves the contact point with the pusher lies inside the friction
    cone; otherwise the pusher slides on a cone edge (ft = +mu fn when it slides to +y, 'left').
    A pusher moving away from the face (or along it without pushing) separates.
    Scalar arithmetic throughout: this runs thousands of times per rollout.
    """
    return _contact(float(v_body[0]), float(v_body[1]), py, p.a_ls, 0.5 * p.side, p.mu_pusher)


def _contact(vx: float, vy: float, py: float, a_ls: tuple[float, float, float], half: float,
             mu: float) -> ContactSolution:
    """`solve_contact` on the parameters' constants (the plant computes them once)."""
    if vx <= 0.0:
        return ContactSolution(SEPARATE, 0.0, 0.0, vy)
    a1, a2, a3 = a_ls
    k11, k12, k22 = a1 + a3 * py * py, a3 * py * half, a2 + a3 * half * half
    det = k11 * k22 - k12 * k12
    fn, ft = (k22 * vx - k12 * vy) / det, (k11 * vy - k12 * vx) / det
    if fn > 0.0 and abs(ft) <= mu * fn * (1.0 + CONE_EDGE_TOL):  # the cone's edge sticks
        return ContactSolution(STICK, fn, ft, 0.0)
    for sign, mode in ((1.0, SLIDE_LEFT), (-1.0, SLIDE_RIGHT)):
        kx, ky = k11 + sign * mu * k12, k12 + sign * mu * k22  # K @ (1, sign mu)
        fn_s = vx / kx
        dpy = vy - fn_s * ky
        if fn_s > 0.0 and sign * dpy >= 0.0:
            return ContactSolution(mode, fn_s, sign * mu * fn_s, dpy)
    raise ArithmeticError(f"no consistent contact mode for v_body=({vx}, {vy}), py={py}")


class ExactPlant:
    """Quasi-static pusher-slider plant driven by world-frame pusher velocities.

    The state is [x, y, theta, py] plus the pusher's gap to the face (m, 0 when touching).
    A pusher that slides past the end of the face (|py| > a/2) is off the slider: it moves on
    freely and the slider stays put.
    """

    def __init__(self, params: SliderParams, substep: float = 0.005):
        self.params = params
        self.substep = substep
        # constants of the hot loop (four field evaluations per RK4 substep)
        self._a_ls, self._half, self._mu = params.a_ls, 0.5 * params.side, params.mu_pusher

    def _field(self, x, gap: float, vwx: float, vwy: float):
        """(dx/dt as 4 floats, d gap/dt, mode) at state x for world pusher velocity (vwx, vwy)."""
        c, s = math.cos(x[2]), math.sin(x[2])
        vbx, vby = c * vwx + s * vwy, -s * vwx + c * vwy
        if gap > 0.0 or abs(x[3]) > self._half:  # off the face or past its end
            return (0.0, 0.0, 0.0, vby), -vbx if gap > 0.0 else 0.0, SEPARATE
        sol = _contact(vbx, vby, x[3], self._a_ls, self._half, self._mu)
        if sol.mode == SEPARATE:
            return (0.0, 0.0, 0.0, sol.dpy), -vbx, SEPARATE
        a1, a2, a3 = self._a_ls
        moment = -x[3] * sol.fn - self._half * sol.ft
        vx, vy, om = a1 * sol.fn, a2 * sol.ft, a3 * moment
        return (c * vx - s * vy, s * vx + c * vy, om, sol.dpy), 0.0, sol.mode

    def step(self, x: np.ndarray, gap: float, v_world: np.ndarray, duration: float):
        """Hold `v_world` (m/s) for `duration` s; returns (x, gap, modes seen per substep)."""
        n = max(1, int(np.ceil(duration / self.substep - 1e-9)))
        dt = duration / n
        vwx, vwy = float(v_world[0]), float(v_world[1])
        x = [float(v) for v in x]
        modes = []

        def shifted(k, g, f):
            return [xi + f * ki for xi, ki in zip(x, k)], max(gap + f * g, 0.0)

        for _ in range(n):
            k1, g1, mode = self._field(x, gap, vwx, vwy)
            k2, g2, _ = self._field(*shifted(k1, g1, 0.5 * dt), vwx, vwy)
            k3, g3, _ = self._field(*shifted(k2, g2, 0.5 * dt), vwx, vwy)
            k4, g4, _ = self._field(*shifted(k3, g3, dt), vwx, vwy)
            x = [xi + dt / 6.0 * (a + 2 * b + 2 * c + d) for xi, a, b, c, d in zip(x, k1, k2, k3, k4)]
            gap = max(gap + dt / 6.0 * (g1 + 2 * g2 + 2 * g3 + g4), 0.0)
            modes.append(mode)
        return np.array(x), gap, modes


def dominant_mode(modes: list[int]) -> int:
    """The mode taken over most of a step's substeps."""
    return int(np.bincount(modes, minlength=4).argmax())


def execute_step(plant: ExactPlant, x: np.ndarray, gap: float, v_world: np.ndarray,
                 duration: float, slip_threshold: float) -> tuple[np.ndarray, float, int]:
    """Hold the world-frame pusher velocity for `duration` s: (next state, gap, mode taken)."""
    x_next, gap, sub = plant.step(x, gap, v_world, duration)
    if dominant_mode(sub) == SEPARATE:
        return x_next, gap, SEPARATE
    slip = (x_next[3] - x[3]) / duration
    return x_next, gap, int(slip_modes(np.array([slip]), slip_threshold)[0])


class MotionConePlantConfig(Strict):
    """The exact quasi-static motion-cone plant, integrated with RK4 substeps."""

    kind: Literal["motion_cone"]
    substep_s: float = Field(0.005, gt=0)
    limit_surface_c_m: float | None = Field(
        None, gt=0, description="the plant's limit-surface ratio c (m), for a plant that "
        "differs from the controller's model; default: the model's (uniform pressure)")


class MotionConePlant(SimulatedPlant):
    """The exact plant with its state, behind the plant interface."""

    def __init__(self, params: SliderParams, substep_s: float, x0: np.ndarray,
                 slip_threshold: float):
        super().__init__()
        self.plant = ExactPlant(params, substep_s)
        self.slip_threshold = slip_threshold
        self._reset(np.asarray(x0, float))

    def describe(self) -> dict[str, float]:
        """Figures of this plant for the trial's row: its limit-surface ratio c (m)."""
        return {"plant_limit_surface_c_m": self.plant.params.c}

    def _state(self) -> np.ndarray:
        return self.x

    def _reset(self, state: np.ndarray) -> None:
        self.x, self.gap = state, 0.0

    def _step(self, v_world: np.ndarray, duration_s: float) -> tuple[np.ndarray, int]:
        self.x, self.gap, mode = execute_step(self.plant, self.x, self.gap, v_world,
                                              duration_s, self.slip_threshold)
        return self.x, mode


def make(cfg: MotionConePlantConfig, params: SliderParams, x0: np.ndarray,
         slip_threshold: float) -> MotionConePlant:
    """The exact plant started at x0 = [x, y, theta, py], with its own limit-surface ratio if
    the config gives one."""
    if cfg.limit_surface_c_m is not None:
        params = params.model_copy(update={"c_m": cfg.limit_surface_c_m})
    return MotionConePlant(params, cfg.substep_s, x0, slip_threshold)


PLANTS.register(PlantKind(name="motion_cone", config=MotionConePlantConfig,
                          world="pusher_slider", make=make))
