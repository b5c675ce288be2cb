"""MIQP backends of one formulations.pusher_slider.miqp.MiqpProblem: `scip` (open) and `gurobi`
(pip licence: size-limited) through cvxpy, `daqp` (open, dual active-set branch-and-bound) on
the matrices directly (cvxpy's DAQP interface refuses integer variables).

cvxpy is imported on first use (it takes most of a second), so NLP-only runs do not pay for it.
Every backend records the MIP gap and whether the time limit cut the solve.
"""
from __future__ import annotations

import time

import numpy as np

from solvers.native_options import gurobi_refusal, keyword_refusal, scip_refusal
from solvers.registry import SolverBackend, register
from solvers.result import SolveResult
from solvers.settings import SolverSettings

GUROBI_SIZE_LIMIT = (200, 2000)  # variables, linear constraints: the pip licence with quadratic terms


def _scip_availability() -> str | None:
    import cvxpy as cp
    return None if "SCIP" in cp.installed_solvers() else "cvxpy cannot find SCIP (pyscipopt)"


def _gurobi_availability() -> str | None:
    import cvxpy as cp
    if "GUROBI" not in cp.installed_solvers():
        return "cvxpy cannot find Gurobi (gurobipy not installed)"
    try:
        import gurobipy as gp
        with gp.Env(params={"OutputFlag": 0}) as env, gp.Model(env=env) as m:
            m.addVar()
            m.optimize()
    except Exception as exc:  # licence problems surface here
        return f"Gurobi cannot start: {exc}"
    return None


def _result(miqp, problem, solution, status_ok: bool, wall: float, gap: float,
            time_limited: bool, extras: dict) -> SolveResult:
    stats = problem.solver_stats
    v = solution() if status_ok else np.array([])
    return SolveResult(
        success=status_ok, status=str(problem.status),
        iterations=int(stats.num_iters or -1) if stats is not None else -1,
        wall_time_s=wall,
        solver_time_s=float(stats.solve_time) if stats is not None and stats.solve_time else wall,
        objective=miqp.objective(v) if status_ok else float("nan"),
        constraint_violation=miqp.violation(v) if status_ok else float("inf"),
        solution=v, extras={"mip_gap": gap, "time_limited": time_limited, **extras})


def solve_scip(miqp, settings: SolverSettings, time_limit_s: float | None = None) -> SolveResult:
    import cvxpy as cp
    params = {"limits/gap": settings.mip_gap, **settings.options}
    if time_limit_s:
        params["limits/time"] = float(time_limit_s)
    t0 = time.perf_counter()
    problem, solution = miqp.to_cvxpy()
    problem.solve(solver=cp.SCIP, scip_params=params)
    wall = time.perf_counter() - t0
    extra = problem.solver_stats.extra_stats or {}
    model = extra.get("model")
    gap = float(model.getGap()) if model is not None else float("nan")
    status = str(extra.get("scip_status", ""))
    limited = status == "timelimit"
    ok = problem.status in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE) or \
        (limited and problem.value is not None)
    return _result(miqp, problem, solution, ok, wall, gap, limited, {"scip_status": status})


def solve_gurobi(miqp, settings: SolverSettings, time_limit_s: float | None = None) -> SolveResult:
    import cvxpy as cp
    import gurobipy as gp
    params = {"MIPGap": settings.mip_gap, "OutputFlag": 1, **settings.options}
    if time_limit_s:
        params["TimeLimit"] = float(time_limit_s)
    t0 = time.perf_counter()
    problem, solution = miqp.to_cvxpy()
    data = problem.get_problem_data(cp.GUROBI)[0]
    n_var, n_con = data["A"].shape[1], data["A"].shape[0] + data["F"].shape[0]
    try:
        problem.solve(solver=cp.GUROBI, **params)
    except (cp.SolverError, gp.GurobiError) as exc:
        if n_var > GUROBI_SIZE_LIMIT[0] or n_con > GUROBI_SIZE_LIMIT[1]:
            raise RuntimeError(
                f"Gurobi failed on a model of {n_var} variables and {n_con} constraints as sent "
                f"by cvxpy; its pip licence allows {GUROBI_SIZE_LIMIT[0]} variables and "
                f"{GUROBI_SIZE_LIMIT[1]} linear constraints with quadratic terms (size-limited): "
                "use condensed: true or a full licence") from exc
        raise
    wall = time.perf_counter() - t0
    model = problem.solver_stats.extra_stats
    gap = float(model.MIPGap) if model is not None and model.SolCount > 0 else float("nan")
    limited = model is not None and model.Status == gp.GRB.TIME_LIMIT
    ok = problem.status in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE) or \
        (limited and problem.value is not None)
    return _result(miqp, problem, solution, ok, wall, gap, limited, {})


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
register(SolverBackend(name="scip", problem_kind="miqp", solve=solve_scip,
                       availability=_scip_availability, check_options=scip_refusal))
register(SolverBackend(name="gurobi", problem_kind="miqp", solve=solve_gurobi,
                       availability=_gurobi_availability, check_options=gurobi_refusal,
                       quiet_options={"OutputFlag": 0}))
