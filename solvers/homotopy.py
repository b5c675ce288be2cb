"""Solving a sequence of NLPs of one layout in turn (a homotopy): each solve starts from the
previous solution (the primal point; IPOPT ignores initial multipliers unless told to warm
start them, so none are passed). The last problem is the one the trial asked for."""
from __future__ import annotations

from dataclasses import replace
from typing import Iterable

from solvers.problems import NlpProblem
from solvers.result import SolveResult
from solvers.settings import SolverSettings


def solve_in_turn(problems: Iterable[NlpProblem], backend, settings: SolverSettings,
                  time_limit_s: float) -> tuple[NlpProblem, SolveResult]:
    """Solve `problems` (built lazily, in order) with `backend`, every solve after the first
    from the previous solution. Returns the last problem and its result with the iterations,
    times and build times summed over the solves and `homotopy_solves`, their number."""
    results, w0 = [], None
    for problem in problems:
        if w0 is not None:
            problem = replace(problem, w0=w0)
        # the trial's limit for every solve, so one built solver serves every trial (the
        # sandbox enforces the trial's own limit)
        res = backend.solve(problem, settings, time_limit_s)
        results.append(res)
        w0 = res.solution
    return problem, replace(res, iterations=sum(r.iterations for r in results),
                            wall_time_s=sum(r.wall_time_s for r in results),
                            solver_time_s=sum(r.solver_time_s for r in results),
                            extras={**res.extras, "homotopy_solves": len(results),
                                    "build_time_s": sum(r.extras.get("build_time_s", 0.0)
                                                        for r in results)})
