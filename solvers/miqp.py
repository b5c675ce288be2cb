"""MIQP backends through cvxpy: `scip` (open, the default) and `gurobi` (pip licence: size-limited).

cvxpy is imported on first use (it takes most of a second), so NLP-only runs do not pay for it.
They solve a formulations.pusher_slider.miqp.MiqpProblem and record the MIP gap and whether the
time limit cut the solve.
"""
from __future__ import annotations

import time

import numpy as np

from solvers.registry import SolverBackend, register
from solvers.result import SolverSettings, SolveResult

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


def _result(problem, status_ok: bool, wall: float, gap: float, time_limited: bool,
            extras: dict) -> SolveResult:
    stats = problem.solver_stats
    return SolveResult(
        success=status_ok, status=str(problem.status),
        iterations=int(stats.num_iters or -1) if stats is not None else -1,
        wall_time_s=wall,
        solver_time_s=float(stats.solve_time) if stats is not None and stats.solve_time else wall,
        objective=float(problem.value) if problem.value is not None else float("nan"),
        constraint_violation=_violation(problem),
        solution=np.concatenate([np.ravel(v.value) for v in problem.variables()
                                 if v.value is not None]) if status_ok else np.array([]),
        extras={"mip_gap": gap, "time_limited": time_limited, **extras})


def _violation(problem) -> float:
    try:
        return float(max((np.max(c.violation()) for c in problem.constraints), default=0.0))
    except (ValueError, TypeError):  # no values: the solve failed
        return float("inf")


def solve_scip(miqp, settings: SolverSettings, time_limit_s: float | None = None) -> SolveResult:
    import cvxpy as cp
    params = {"limits/gap": settings.mip_gap, **settings.options}
    if time_limit_s:
        params["limits/time"] = float(time_limit_s)
    t0 = time.perf_counter()
    miqp.problem.solve(solver=cp.SCIP, scip_params=params)
    wall = time.perf_counter() - t0
    extra = miqp.problem.solver_stats.extra_stats or {}
    model = extra.get("model")
    gap = float(model.getGap()) if model is not None else float("nan")
    status = str(extra.get("scip_status", ""))
    limited = status == "timelimit"
    ok = miqp.problem.status in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE) or \
        (limited and miqp.problem.value is not None)
    return _result(miqp.problem, ok, wall, gap, limited, {"scip_status": status})


def solve_gurobi(miqp, settings: SolverSettings, time_limit_s: float | None = None) -> SolveResult:
    import cvxpy as cp
    import gurobipy as gp
    params = {"MIPGap": settings.mip_gap, "OutputFlag": 1, **settings.options}
    if time_limit_s:
        params["TimeLimit"] = float(time_limit_s)
    t0 = time.perf_counter()
    data = miqp.problem.get_problem_data(cp.GUROBI)[0]
    n_var, n_con = data["A"].shape[1], data["A"].shape[0] + data["F"].shape[0]
    try:
        miqp.problem.solve(solver=cp.GUROBI, **params)
    except (cp.SolverError, gp.GurobiError) as exc:
        if n_var > GUROBI_SIZE_LIMIT[0] or n_con > GUROBI_SIZE_LIMIT[1]:
            raise RuntimeError(
                f"Gurobi failed on a model of {n_var} variables and {n_con} constraints as sent "
                f"by cvxpy; its pip licence allows {GUROBI_SIZE_LIMIT[0]} variables and "
                f"{GUROBI_SIZE_LIMIT[1]} linear constraints with quadratic terms (size-limited): "
                "use condensed: true or a full licence") from exc
        raise
    wall = time.perf_counter() - t0
    model = miqp.problem.solver_stats.extra_stats
    gap = float(model.MIPGap) if model is not None and model.SolCount > 0 else float("nan")
    limited = model is not None and model.Status == gp.GRB.TIME_LIMIT
    ok = miqp.problem.status in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE) or \
        (limited and miqp.problem.value is not None)
    return _result(miqp.problem, ok, wall, gap, limited, {})


register(SolverBackend(name="scip", problem_kind="miqp", solve=solve_scip,
                       availability=_scip_availability))
register(SolverBackend(name="gurobi", problem_kind="miqp", solve=solve_gurobi,
                       availability=_gurobi_availability))
