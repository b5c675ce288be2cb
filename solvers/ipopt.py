"""`ipopt`: IPOPT through CasADi, with MUMPS (HSL's solvers are not on PyPI). IPOPT scales the
objective itself (nlp_scaling_method), so it takes no `objective_scaling`."""
from __future__ import annotations

from solvers.casadi_nlp import register_casadi
from solvers.problems import NlpProblem


def ipopt_options(tol: float, max_iter: int, native: dict, time_limit_s: float | None,
                  problem: NlpProblem) -> tuple[str, dict]:
    """`tol` as IPOPT's tol and constr_viol_tol; the time limit as max_wall_time."""
    ipopt = {"tol": tol, "constr_viol_tol": tol, "max_iter": max_iter, "print_level": 5,
             "sb": "yes", "linear_solver": "mumps"}
    if time_limit_s:
        ipopt["max_wall_time"] = float(time_limit_s)
    ipopt.update(native)
    return "ipopt", {"ipopt": ipopt, "print_time": False, "record_time": True}


register_casadi("ipopt", "ipopt", ipopt_options, optional=("derivatives",),
                quiet={"print_level": 0})
