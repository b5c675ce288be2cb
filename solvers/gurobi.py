"""`gurobi`: Gurobi through cvxpy on the MIQP's cvxpy view (the pip licence is size-limited:
use the condensed MIQP, or a full licence); records the MIP gap and whether its time limit cut
the solve."""
from __future__ import annotations

import time


from solvers.cvxpy_miqp import MIP_GAP, miqp_result
from solvers.native_options import gurobi_refusal
from solvers.registry import SolverBackend, register
from solvers.result import SolveResult
from solvers.settings import SolverSettings

GUROBI_SIZE_LIMIT = (200, 2000)  # variables, linear constraints: the pip licence with quadratic terms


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
    return miqp_result(miqp, problem, solution, ok, wall, gap, limited, {})


register(SolverBackend(name="gurobi", problem_kind="miqp", solve=solve_gurobi,
                       availability=_gurobi_availability, check_options=gurobi_refusal,
                       quiet_options={"OutputFlag": 0}, settings=(MIP_GAP,)))
