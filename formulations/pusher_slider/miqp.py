"""The hybrid MIQP of Hogan & Rodriguez for pusher-slider tracking, built with cvxpy.

Deviations (dx, du) from a nominal trajectory (x_nom (4, N+1), u_nom (3, N)) obey the dynamics
linearised about it, dx_{k+1} = A_k dx_k + B_k du_k + r_k, with r_k the nominal's own Euler
residual. The horizon is cut into aggregated sections (e.g. {1,5,5,5,5,5,5,4}); each section
picks one contact mode with one-hot binaries (stick, slide_left, slide_right), imposed on the
absolute inputs u = u_nom + du with big-M:
- stick:       |dpy| <= M_v (1 - z_stick)
- slide_left:  ft >= mu fn - M_f (1 - z_left),   dpy >= -M_v (1 - z_left)
- slide_right: ft <= -mu fn + M_f (1 - z_right), dpy <= M_v (1 - z_right)
The friction cone |ft| <= mu fn, 0 <= fn <= fn_max, |dpy| <= dpy_max and |py| <= py_max hold
always. Cost: sum dx' Q dx + du' R du + dx_N' Q_N dx_N + sum_j W_j (z_left_j + z_right_j).
`condensed=True` eliminates the states through the dynamics so the model has only inputs and
binaries (it then fits Gurobi's size-limited pip licence).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import casadi as ca
import cvxpy as cp
import numpy as np

from formulations.pusher_slider.model import SliderParams, dynamics
from formulations.pusher_slider.nlp import PushingLimits, TrackingWeights


@dataclass
class MiqpProblem:
    """A cvxpy mixed-integer problem and a decoder of its solution to named trajectories."""

    problem: cp.Problem
    decode: Callable[[], dict[str, np.ndarray]]
    meta: dict


@dataclass(frozen=True)
class HybridSettings:
    """Aggregated sections (steps per section), mode weights W_j, big-M values (N, m/s)."""

    sections: tuple[int, ...]
    mode_weights: tuple[float, ...]
    big_m_force: float
    big_m_velocity: float
    condensed: bool = False


def linearise(params: SliderParams, h: float, x_nom: np.ndarray, u_nom: np.ndarray):
    """A_k (N, 4, 4), B_k (N, 4, 3) and residuals r_k (N, 4) of the Euler step about the nominal."""
    x, u = ca.SX.sym("x", 4), ca.SX.sym("u", 3)
    step = x + h * ca.vertcat(*dynamics(x, u, params, ca))
    fun = ca.Function("lin", [x, u], [step, ca.jacobian(step, x), ca.jacobian(step, u)])
    n = u_nom.shape[1]
    a, b, r = np.zeros((n, 4, 4)), np.zeros((n, 4, 3)), np.zeros((n, 4))
    for k in range(n):
        s, ak, bk = fun(x_nom[:, k], u_nom[:, k])
        a[k], b[k] = np.asarray(ak), np.asarray(bk)
        r[k] = np.asarray(s).ravel() - x_nom[:, k + 1]
    return a, b, r


def condense(a: np.ndarray, b: np.ndarray, r: np.ndarray, dx0: np.ndarray):
    """dX = G dU + e with dX = [dx_0; ...; dx_N] (4(N+1)) and dU = [du_0; ...] (3N)."""
    n = a.shape[0]
    g = np.zeros((4 * (n + 1), 3 * n))
    e = np.zeros(4 * (n + 1))
    e[:4] = dx0
    for k in range(n):
        rows, prev = slice(4 * (k + 1), 4 * (k + 2)), slice(4 * k, 4 * (k + 1))
        g[rows] = a[k] @ g[prev]
        g[rows, 3 * k:3 * k + 3] += b[k]
        e[rows] = a[k] @ e[prev] + r[k]
    return g, e


def section_of_step(sections: tuple[int, ...]) -> np.ndarray:
    """Section index of every step of the horizon."""
    return np.repeat(np.arange(len(sections)), sections)


def build_hybrid_miqp(params: SliderParams, limits: PushingLimits, weights: TrackingWeights,
                      hybrid: HybridSettings, h: float, x_init: np.ndarray,
                      x_nom: np.ndarray, u_nom: np.ndarray) -> MiqpProblem:
    """The MIQP for one control step: track the nominal from the measured state `x_init`."""
    n = u_nom.shape[1]
    if sum(hybrid.sections) != n:
        raise ValueError(f"sections {hybrid.sections} cover {sum(hybrid.sections)} steps, "
                         f"the horizon has {n}")
    mu = params.mu_pusher
    a, b, r = linearise(params, h, x_nom, u_nom)
    q, q_n, rr = (np.diag(w) for w in (weights.q, weights.q_n, weights.r))
    # du_flat = [du_0; du_1; ...]: a plain variable, so quad_form adds no auxiliary columns
    du_flat = cp.Variable(3 * n, name="du")
    du = cp.reshape(du_flat, (3, n), order="F")
    z = cp.Variable((3, len(hybrid.sections)), boolean=True, name="modes")
    dx0 = np.asarray(x_init, float) - x_nom[:, 0]
    cons = [cp.sum(z, axis=0) == 1]
    if hybrid.condensed:
        g, e = condense(a, b, r, dx0)
        q_big = np.kron(np.eye(n + 1), q)
        q_big[-4:, -4:] = q_n
        q_big[:4, :4] = q  # dx_0 is fixed; kept for the same objective value
        hess = g.T @ q_big @ g + np.kron(np.eye(n), rr)
        hess = 0.5 * (hess + hess.T)
        cost = cp.quad_form(du_flat, cp.psd_wrap(hess)) + 2 * (g.T @ q_big @ e) @ du_flat \
            + float(e @ q_big @ e)
        dx = cp.reshape(g @ du_flat + e, (4, n + 1), order="F")
    else:
        dx = cp.Variable((4, n + 1), name="dx")
        cons += [dx[:, 0] == dx0]
        cons += [dx[:, k + 1] == a[k] @ dx[:, k] + b[k] @ du[:, k] + r[k] for k in range(n)]
        cost = sum(cp.quad_form(dx[:, k], q) + cp.quad_form(du[:, k], rr) for k in range(n)) \
            + cp.quad_form(dx[:, n], q_n)
    u = u_nom + du
    fn, ft, dpy = u[0], u[1], u[2]
    sec = section_of_step(hybrid.sections)
    zs, zl, zr = z[0, sec], z[1, sec], z[2, sec]
    mf, mv = hybrid.big_m_force, hybrid.big_m_velocity
    cons += [fn >= 0, fn <= limits.fn_max, ft <= mu * fn, -ft <= mu * fn,
             dpy <= limits.dpy_max, dpy >= -limits.dpy_max,
             x_nom[3, 1:] + dx[3, 1:] <= limits.py_max, x_nom[3, 1:] + dx[3, 1:] >= -limits.py_max,
             dpy <= mv * (1 - zs), -dpy <= mv * (1 - zs),
             ft >= mu * fn - mf * (1 - zl), dpy >= -mv * (1 - zl),
             ft <= -mu * fn + mf * (1 - zr), dpy <= mv * (1 - zr)]
    cost = cost + np.asarray(hybrid.mode_weights) @ (z[1] + z[2])
    problem = cp.Problem(cp.Minimize(cost), cons)

    def decode() -> dict[str, np.ndarray]:
        return {"x": x_nom + np.asarray(dx.value), "u": u_nom + np.asarray(du.value),
                "modes": np.argmax(z.value, axis=0)}

    return MiqpProblem(problem=problem, decode=decode,
                       meta={"n": n, "binaries": z.size, "condensed": hybrid.condensed})
