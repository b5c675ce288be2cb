"""`daqp`: DAQP (open, dual active-set branch-and-bound) on the MIQP's matrices directly
(cvxpy's DAQP interface refuses integer variables)."""
from __future__ import annotations

import time

import numpy as np

from solvers.native_options import keyword_refusal
from solvers.registry import SolverBackend, register
from solvers.result import SolveResult
from solvers.settings import SolverSettings

DAQP_EXIT = {1: "optimal", 2: "soft optimal", -1: "infeasible", -2: "cycling",
             -3: "unbounded", -4: "iteration limit", -5: "non-convex", -6: "initial point infeasible"}
DAQP_EQUALITY, DAQP_BINARY = 5, 16
DAQP_INF = 1e30


def _daqp_availability() -> str | None:
    try:
        import daqp  # noqa: F401
    except ImportError as exc:
        return f"daqp cannot be imported: {exc}"
    return None


def solve_daqp(miqp, settings: SolverSettings, time_limit_s: float | None = None) -> SolveResult:
    """DAQP on the matrices: simple bounds first (binaries flagged), then the rows of A.

    DAQP's dual active-set method needs a positive definite Hessian; the MIQP has none along
    the binaries and the unweighted states, so `hessian_regularisation` (in the options,
    default 1e-6) is added to its diagonal. The reported objective is the unregularised one.
    DAQP's branch-and-bound has no relative-gap or wall-time setting: it solves to optimality
    within its tolerances. Other options go to DAQP unchanged (e.g. iter_limit, primal_tol).
    """
    import daqp
    options = dict(settings.options)
    hess = miqp.h + options.pop("hessian_regularisation", 1e-6) * np.eye(miqp.f.size)
    upper = np.minimum(np.concatenate([miqp.ub, miqp.hi]), DAQP_INF)
    lower = np.maximum(np.concatenate([miqp.lb, miqp.lo]), -DAQP_INF)
    sense = np.where(lower == upper, DAQP_EQUALITY, 0).astype(np.int32)
    sense[:miqp.binary.size][miqp.binary] = DAQP_BINARY
    t0 = time.perf_counter()
    v, _, flag, info = daqp.solve(hess, miqp.f, miqp.a, upper, lower, sense, **options)
    wall = time.perf_counter() - t0
    ok = flag in (1, 2)
    v = np.asarray(v) if ok else np.array([])
    return SolveResult(
        success=ok, status=DAQP_EXIT.get(flag, f"exit flag {flag}"),
        iterations=int(info.get("iterations", -1)), wall_time_s=wall,
        solver_time_s=float(info.get("solve_time", wall)) + float(info.get("setup_time", 0.0)),
        objective=miqp.objective(v) if ok else float("nan"),
        constraint_violation=miqp.violation(v) if ok else float("inf"), solution=v,
        extras={"mip_gap": 0.0 if ok else float("nan"), "time_limited": False,
                "nodes": int(info.get("nodes", -1))})


def _daqp_refusal(settings: SolverSettings) -> str | None:
    import daqp
    return keyword_refusal(daqp.solve, settings, {"hessian_regularisation"},
                           set_by_backend={"blower", "sense"})


register(SolverBackend(name="daqp", problem_kind="miqp", solve=solve_daqp,
                       availability=_daqp_availability, check_options=_daqp_refusal))
