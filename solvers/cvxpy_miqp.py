"""What the MIQP backends through cvxpy share (solvers/scip.py, gurobi.py): the SolveResult of
a solved cvxpy view of a solvers.problems.MiqpProblem. cvxpy is imported on first use (it
takes most of a second), so NLP-only runs do not pay for it."""
from __future__ import annotations

import numpy as np
from pydantic import Field

from solvers.result import SolveResult
from solvers.settings import Setting

MIP_GAP = Setting("mip_gap", float, Field(1e-4, ge=0, description=(
    "the relative MIP gap at which the branch and bound stops")))


def miqp_result(miqp, problem, solution, status_ok: bool, wall: float, gap: float,
                time_limited: bool, extras: dict, status: str | None = None) -> SolveResult:
    """`status` replaces cvxpy's where the backend reads its solver's own better."""
    stats = problem.solver_stats
    v = solution() if status_ok else np.array([])
    return SolveResult(
        success=status_ok, status=status or str(problem.status),
        iterations=int(stats.num_iters or -1) if stats is not None else -1,
        wall_time_s=wall,
        solver_time_s=float(stats.solve_time) if stats is not None and stats.solve_time else wall,
        objective=miqp.objective(v) if status_ok else float("nan"),
        constraint_violation=miqp.violation(v) if status_ok else float("inf"),
        solution=v, extras={"mip_gap": gap, "time_limited": time_limited, **extras})
