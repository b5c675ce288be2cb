"""`scip`: SCIP (open) through cvxpy on the MIQP's cvxpy view; records the MIP gap and
whether its time limit cut the solve. A stop on the declared gap (SCIP's `gaplimit`) is an
optimum, as Gurobi reports it; cvxpy calls it inaccurate and warns, so that warning is
dropped there and kept for every other status."""
from __future__ import annotations

import time
import warnings

from solvers.cvxpy_miqp import MIP_GAP, miqp_result
from solvers.native_options import scip_refusal
from solvers.registry import SolverBackend, register
from solvers.result import SolveResult
from solvers.settings import SolverSettings


def _scip_availability() -> str | None:
    import cvxpy as cp
    return None if "SCIP" in cp.installed_solvers() else "cvxpy cannot find SCIP (pyscipopt)"


def solve_scip(miqp, settings: SolverSettings, time_limit_s: float | None = None) -> SolveResult:
    import cvxpy as cp
    params = {"limits/gap": settings.mip_gap, **settings.options}
    if time_limit_s:
        params["limits/time"] = float(time_limit_s)
    t0 = time.perf_counter()
    problem, solution = miqp.to_cvxpy()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        problem.solve(solver=cp.SCIP, scip_params=params)
    wall = time.perf_counter() - t0
    extra = problem.solver_stats.extra_stats or {}
    model = extra.get("model")
    gap = float(model.getGap()) if model is not None else float("nan")
    status = str(extra.get("scip_status", ""))
    within_gap = status == "gaplimit" and problem.status == cp.OPTIMAL_INACCURATE
    for w in caught:
        if not (within_gap and "may be inaccurate" in str(w.message)):
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    limited = status == "timelimit"
    ok = problem.status in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE) or \
        (limited and problem.value is not None)
    return miqp_result(miqp, problem, solution, ok, wall, gap, limited, {"scip_status": status},
                       status=cp.OPTIMAL if within_gap else None)


register(SolverBackend(name="scip", problem_kind="miqp", solve=solve_scip,
                       availability=_scip_availability, check_options=scip_refusal,
                       settings=(MIP_GAP,)))
