"""`sqp`: CasADi's sqpmethod; QP subproblems by OSQP, or by another CasADi QP plugin named in
the native option `qpsol` (e.g. HPIPM, which detects the OCP's stage structure); exact or
Gauss-Newton Hessian (`hessian`), a fixed number of iterations as a success
(`real_time_iteration`), `objective_scaling`."""
from __future__ import annotations

from typing import Literal

from pydantic import Field

from solvers.casadi_nlp import OBJECTIVE_SCALING, register_casadi
from solvers.problems import NlpProblem
from solvers.settings import Setting

HESSIAN = Setting("hessian", Literal["exact", "gauss_newton"], Field(
    "exact", description="'gauss_newton' uses the cost's Hessian alone "
    "(solvers.casadi_nlp.gauss_newton_hessian)"))
REAL_TIME_ITERATION = Setting("real_time_iteration", bool, Field(
    False, description="stopping at max_iter is a success (the last iterate used): a fixed "
    "number of iterations per control step"))

QP_OPTIONS = {  # per QP solver of sqpmethod, as functions of the NLP tolerance
    "osqp": lambda tol: {"osqp": {"verbose": False, "eps_abs": tol * 1e-2, "eps_rel": tol * 1e-2,
                                  "max_iter": 4000}},
    "hpipm": lambda tol: {"hpipm": {"mode": "robust"}},  # OCP structure detected by CasADi
}


def sqp_options(tol: float, max_iter: int, native: dict, time_limit_s: float | None,
                problem: NlpProblem) -> tuple[str, dict]:
    qpsol = native.pop("qpsol", "osqp")
    qp = QP_OPTIONS.get(qpsol, lambda _: {})(tol)
    qp.update(native.pop("qpsol_options", {}))
    opts = {"qpsol": qpsol, "convexify_strategy": "eigen-clip", "convexify_margin": 1e-6,
            "tol_pr": tol, "tol_du": tol, "max_iter": max_iter,
            "qpsol_options": {**qp, "error_on_fail": False},
            "error_on_fail": False, "print_time": False, "record_time": True}
    opts.update(native)
    return "sqpmethod", opts


def with_osqp(opts: dict) -> bool:
    """Whether sqpmethod solves its QPs by OSQP: such a built solver's results depend on the
    solves it made before (measured: the same planning problem solved alone and after another
    differs in its 6th digit; IPOPT, Fatrop and the SQP with HPIPM do not)."""
    return opts.get("qpsol") == "osqp"


register_casadi("sqp", "sqpmethod", sqp_options,
                settings=(HESSIAN, REAL_TIME_ITERATION, OBJECTIVE_SCALING),
                quiet={"print_iteration": False, "print_header": False, "print_status": False},
                carries_state=with_osqp)
