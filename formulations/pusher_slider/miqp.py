"""The hybrid MIQP of Hogan & Rodriguez for pusher-slider tracking, as matrices and in cvxpy.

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

The problem is built once as matrices (`MiqpProblem`): min 0.5 v'Hv + f'v + c subject to
lo <= A v <= hi and lb <= v <= ub, with some v binary, v = [du; dx; z] (dx left out when
`condensed=True` eliminates the states through the dynamics, which then fits Gurobi's
size-limited pip licence). Every backend solves these same matrices: cvxpy (SCIP, Gurobi)
through `to_cvxpy`, DAQP directly.
"""
from __future__ import annotations

from typing import Literal

import casadi as ca
import numpy as np
from pydantic import Field, model_validator

from formulations.pusher_slider.model import SliderParams, dynamics
from formulations.pusher_slider.scene import PushingLimits, PushingProblem, TrackingWeights
from formulations.registry import FORMULATIONS, FormulationKind
from common.schema import Strict
from solvers.problems import MiqpProblem


class QsMiqpFormulation(Strict):
    """The hybrid MIQP: aggregated sections (steps per section), mode weights W_j, big-M
    values (N, m/s), and whether the states are eliminated (`condensed`)."""

    kind: Literal["qs_miqp"]
    sections: tuple[int, ...] = (1, 5, 5, 5, 5, 5, 5, 4)
    mode_weights: tuple[float, ...] = (0.0, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1)
    big_m_force: float = Field(0.6, gt=0)
    big_m_velocity: float = Field(0.2, gt=0)
    condensed: bool = False

    @model_validator(mode="after")
    def _sections_match(self):
        if len(self.mode_weights) != len(self.sections):
            raise ValueError(f"mode_weights has {len(self.mode_weights)} entries but sections has "
                             f"{len(self.sections)}; give one weight per section")
        return self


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
                      hybrid: QsMiqpFormulation, h: float, x_init: np.ndarray,
                      x_nom: np.ndarray, u_nom: np.ndarray) -> MiqpProblem:
    """The MIQP for one control step: track the nominal from the measured state `x_init`."""
    n = u_nom.shape[1]
    if sum(hybrid.sections) != n:
        raise ValueError(f"sections {hybrid.sections} cover {sum(hybrid.sections)} steps, "
                         f"the horizon has {n}")
    mu, n_sec = params.mu_pusher, len(hybrid.sections)
    a, b, r = linearise(params, h, x_nom, u_nom)
    q, q_n, rr = (np.diag(w) for w in (weights.q, weights.q_n, weights.r))
    q_big = np.kron(np.eye(n + 1), q)
    q_big[-4:, -4:] = q_n
    dx0 = np.asarray(x_init, float) - x_nom[:, 0]
    n_du, n_dx = 3 * n, 0 if hybrid.condensed else 4 * (n + 1)
    n_v = n_du + n_dx + 3 * n_sec
    iu, iz = np.arange(n_du), n_du + n_dx + np.arange(3 * n_sec)  # z = [stick, left, right] per section
    hess, grad = np.zeros((n_v, n_v)), np.zeros(n_v)
    rows: list[tuple[np.ndarray, float, float]] = []

    def row(coef: dict[int, float], lo: float, hi: float) -> None:
        vec = np.zeros(n_v)
        for i, c in coef.items():
            vec[i] += c
        rows.append((vec, lo, hi))

    lb, ub = np.full(n_v, -np.inf), np.full(n_v, np.inf)
    if hybrid.condensed:  # dX = G dU + e
        g, e = condense(a, b, r, dx0)
        hess[:n_du, :n_du] = 2 * (g.T @ q_big @ g + np.kron(np.eye(n), rr))
        grad[:n_du] = 2 * g.T @ q_big @ e
        const = float(e @ q_big @ e)
        for k in range(1, n + 1):  # |py_k| <= py_max through the condensed states
            vec = np.zeros(n_v)
            vec[:n_du] = g[4 * k + 3]
            rows.append((vec, -limits.py_max - x_nom[3, k] - e[4 * k + 3],
                         limits.py_max - x_nom[3, k] - e[4 * k + 3]))
    else:
        ix = n_du + np.arange(n_dx)
        hess[np.ix_(iu, iu)] = 2 * np.kron(np.eye(n), rr)
        hess[np.ix_(ix, ix)] = 2 * q_big
        const = 0.0
        lb[ix[:4]] = ub[ix[:4]] = dx0
        lb[ix[7::4]] = -limits.py_max - x_nom[3, 1:]
        ub[ix[7::4]] = limits.py_max - x_nom[3, 1:]
        for k in range(n):  # dx_{k+1} - A_k dx_k - B_k du_k = r_k
            for i in range(4):
                vec = np.zeros(n_v)
                vec[ix[4 * (k + 1) + i]] = 1.0
                vec[ix[4 * k:4 * k + 4]] -= a[k][i]
                vec[iu[3 * k:3 * k + 3]] -= b[k][i]
                rows.append((vec, r[k][i], r[k][i]))
    mf, mv = hybrid.big_m_force, hybrid.big_m_velocity
    sec = section_of_step(hybrid.sections)
    for j in range(n_sec):  # one mode per section
        row({iz[3 * j]: 1.0, iz[3 * j + 1]: 1.0, iz[3 * j + 2]: 1.0}, 1.0, 1.0)
        grad[iz[3 * j + 1]] = grad[iz[3 * j + 2]] = hybrid.mode_weights[j]
    for k in range(n):
        fn0, ft0, dp0 = u_nom[:, k]
        dfn, dft, ddp = iu[3 * k:3 * k + 3]
        zs, zl, zr = iz[3 * sec[k]:3 * sec[k] + 3]
        lb[dfn], ub[dfn] = -fn0, limits.fn_max - fn0
        lb[ddp], ub[ddp] = -limits.dpy_max - dp0, limits.dpy_max - dp0
        row({dft: 1.0, dfn: -mu}, -np.inf, mu * fn0 - ft0)           # ft <= mu fn
        row({dft: -1.0, dfn: -mu}, -np.inf, mu * fn0 + ft0)          # -ft <= mu fn
        row({ddp: 1.0, zs: mv}, -np.inf, mv - dp0)                   # stick
        row({ddp: -1.0, zs: mv}, -np.inf, mv + dp0)
        row({dft: 1.0, dfn: -mu, zl: -mf}, mu * fn0 - ft0 - mf, np.inf)  # slide left
        row({ddp: 1.0, zl: -mv}, -mv - dp0, np.inf)
        row({dft: 1.0, dfn: mu, zr: mf}, -np.inf, mf - ft0 - mu * fn0)   # slide right
        row({ddp: 1.0, zr: mv}, -np.inf, mv - dp0)
    lb[iz], ub[iz] = 0.0, 1.0
    binary = np.zeros(n_v, bool)
    binary[iz] = True

    def decode(v: np.ndarray) -> dict[str, np.ndarray]:
        du = v[iu].reshape((3, n), order="F")
        dx = (g @ v[iu] + e) if hybrid.condensed else v[n_du:n_du + n_dx]
        z = v[iz].reshape((3, n_sec), order="F")
        return {"x": x_nom + dx.reshape((4, n + 1), order="F"), "u": u_nom + du,
                "modes": np.argmax(z, axis=0)}

    mat = np.array([rw[0] for rw in rows])
    return MiqpProblem(h=hess, f=grad, c=const, a=mat, lo=np.array([rw[1] for rw in rows]),
                       hi=np.array([rw[2] for rw in rows]), lb=lb, ub=ub, binary=binary,
                       decode=decode,
                       meta={"n": n, "binaries": 3 * n_sec, "condensed": hybrid.condensed})


def build(cfg: QsMiqpFormulation, task: PushingProblem, x_init: np.ndarray, x_ref: np.ndarray,
          u_nominal: np.ndarray, guess: dict | None = None) -> MiqpProblem:
    """The MIQP of one solve, linearised about the reference states and nominal inputs (a
    guess is not used: the MIQP is convex in its continuous part)."""
    return build_hybrid_miqp(task.slider, task.limits, task.weights, cfg, task.horizon.h,
                             x_init, x_ref, u_nominal)


def plan(problem: MiqpProblem, solution: np.ndarray) -> dict[str, np.ndarray]:
    """States 'x' (4, N+1), inputs 'u' (3, N) and the mode per section of a solution."""
    return problem.decode(solution)


def check(cfg: QsMiqpFormulation, task: PushingProblem) -> None:
    if sum(cfg.sections) != task.horizon.n:
        raise ValueError(f"formulation.sections {list(cfg.sections)} cover {sum(cfg.sections)} "
                         f"steps but task.horizon.n is {task.horizon.n}")


FORMULATIONS.register(FormulationKind(name="qs_miqp", config=QsMiqpFormulation,
                                      problem_kind="miqp", build=build, plan=plan, check=check))
