"""`snopt` backend: SNOPT through the Drake wheel's SnoptSolver (optional extra `snopt`).

The CasADi NLP is handed to a Drake MathematicalProgram as one cost and its constraint, one
block or cut into row blocks (`constraint_block_columns`, solvers.snopt_blocks), whose values
and Jacobians (with their sparsity pattern) come from CasADi functions; Drake passes
AutoDiffXd arrays, which are answered with InitializeAutoDiff(value, gradient). Drake's result
has no iteration count: SNOPT writes its print file to a scratch directory, the major
iterations are read from its summary, and the file goes to stdout (the trial's solver log).
With `Verify level` above 0 SNOPT first checks the derivatives by finite differences; that
check's time is reported apart (`verify_time_s`) and left out of the solve's wall and solver
times. `function_time_s` is the time the solve (the check apart) spent in the evaluations
SNOPT asked for, through Drake and CasADi, over `function_calls` of them; the rest of its wall
time is SNOPT's own.
"""
from __future__ import annotations

import re
import sys
import tempfile
import time
from pathlib import Path

import casadi as ca
import numpy as np
from pydantic import Field

from solvers.casadi_nlp import bound_violation
from solvers.compiled_stages import DERIVATIVES, derivative_functions
from solvers.native_options import nlp_refusal, type_refusal
from solvers.problems import NlpProblem
from solvers.registry import SolverBackend, register
from solvers.result import SolveResult
from solvers.settings import Setting
from solvers.snopt_blocks import chain, row_blocks
from solvers.snopt_options import TYPES as SNOPT_TYPES

CONSTRAINT_BLOCK_COLUMNS = Setting("constraint_block_columns", int, Field(
    0, ge=0, description="the constraint handed to Drake in contiguous row blocks, each bound "
    "to the columns its rows use, at most this many (or the widest row's); 0: one block over "
    "every column (solvers.snopt_blocks)"))

_CACHE: dict[str, tuple] = {}


def _availability() -> str | None:
    try:
        from pydrake.solvers import SnoptSolver
    except ImportError:
        return "the optional extra 'snopt' (pip package drake) is not installed"
    if not SnoptSolver().available():
        return "pydrake is installed but its SnoptSolver is not available"
    if not SnoptSolver().enabled():
        return "pydrake's SnoptSolver is not enabled"
    return None


def _functions(problem: NlpProblem, derivatives: str):
    """(f, grad f) and (g, jac g) of (w, p), and the Jacobian's pattern (rows, cols)."""
    key = (problem.structure_key, derivatives)
    if key not in _CACHE:
        if derivatives == "compiled_stages":
            compiled = derivative_functions(problem)
            w, p = ca.MX.sym("w", problem.w.shape[0]), ca.MX.sym("p", problem.p.shape[0])
            unscaled = ca.vertcat(p, 1.0)
            f = ca.Function("f", [w, p], compiled["grad_f"](w, unscaled))
            g = ca.Function("g", [w, p], compiled["jac_g"](w, unscaled))
        else:
            f = ca.Function("f", [problem.w, problem.p],
                            [problem.f, ca.gradient(problem.f, problem.w)])
            g = ca.Function("g", [problem.w, problem.p],
                            [problem.g, ca.jacobian(problem.g, problem.w)])
        rows, cols = g.sparsity_out(1).get_triplet()
        _CACHE[key] = (f, g, (np.array(rows, int), np.array(cols, int)))
    return _CACHE[key]


def major_iterations(print_file: str) -> int:
    """SNOPT's major iteration count from its print file's summary (-1 if it has none)."""
    found = re.findall(r"No\. of major iterations\s+(\d+)", print_file)
    return int(found[-1]) if found else -1


def solve(problem: NlpProblem, settings: SolverSettings,
          time_limit_s: float | None = None) -> SolveResult:
    from pydrake.autodiffutils import ExtractValue, InitializeAutoDiff
    from pydrake.solvers import CommonSolverOption, MathematicalProgram, SnoptSolver, SolverOptions

    t_build = time.perf_counter()
    f_fun, g_fun, pattern = _functions(problem, settings.derivatives)
    p_val = problem.p_value
    prog = MathematicalProgram()
    w = prog.NewContinuousVariables(problem.w.shape[0], "w")

    seeded: list[bool] = []
    at: dict[str, np.ndarray] = {}
    calls = VerificationClock()
    evaluations: list[tuple[bool, float]] = []  # (during the derivative check, seconds)

    def cost(z):
        """f and its gradient; g and its Jacobian at the same point, for the blocks below
        (Drake evaluates the cost first at every point SNOPT asks for)."""
        t = time.perf_counter()
        v = ExtractValue(z).ravel()
        checking = calls.saw(v)
        fv, gf = f_fun(v, p_val)
        gv, jg = g_fun(v, p_val)
        at.update(x=v, g=np.asarray(gv).ravel(), nz=np.asarray(jg.nonzeros()).ravel())
        grad = chain(np.asarray(gf).T, z, seeded)
        out = InitializeAutoDiff(np.array([float(fv)]), grad)[0, 0]
        evaluations.append((checking, time.perf_counter() - t))
        return out

    prog.AddCost(cost, w)
    columns = settings.constraint_block_columns or problem.w.shape[0]
    for block in row_blocks(*pattern, problem.g.shape[0], min_columns=columns):
        binding = prog.AddConstraint(block.evaluator(at), problem.lbg[block.rows],
                                     problem.ubg[block.rows], w[block.cols])
        # SNOPT then factorises sparsely
        binding.evaluator().SetGradientSparsityPattern(block.sparsity())
    prog.AddBoundingBoxConstraint(problem.lbw, problem.ubw, w)
    prog.SetInitialGuess(w, problem.w0)
    opts = SolverOptions()
    sid = SnoptSolver().solver_id()
    native = {"Major optimality tolerance": settings.tol,
              "Major feasibility tolerance": settings.tol,
              "Major iterations limit": settings.max_iter,
              "Iterations limit": 100 * settings.max_iter}
    if time_limit_s:
        native["Time limit"] = float(time_limit_s)
    native.update(settings.options)
    for k, v in native.items():
        opts.SetOption(sid, k, v)
    build_s = time.perf_counter() - t_build
    with tempfile.TemporaryDirectory(prefix="stc_cip_snopt_") as tmp:
        print_path = Path(tmp) / "snopt.out"
        opts.SetOption(CommonSolverOption.kPrintFileName, str(print_path))
        t0 = calls.start = time.perf_counter()
        res = SnoptSolver().Solve(prog, problem.w0, opts)
        wall = time.perf_counter() - t0
        log = print_path.read_text(errors="replace") if print_path.exists() else ""
    sys.stdout.write(log)
    wsol = np.asarray(res.GetSolution(w)).ravel()
    gv, _ = g_fun(wsol, p_val)
    gv = np.asarray(gv).ravel()
    violation = max(bound_violation(wsol, problem.lbw, problem.ubw),
                    bound_violation(gv, problem.lbg, problem.ubg))
    details = res.get_solver_details()
    verifying = int(native.get("Verify level", 0)) > 0
    verify_s = calls.verification_s() if verifying else 0.0
    solving = [d for checking, d in evaluations if not (verifying and checking)]
    return SolveResult(
        success=bool(res.is_success()), status=f"{res.get_solution_result().name} (info {details.info})",
        iterations=major_iterations(log), wall_time_s=wall - verify_s,
        solver_time_s=float(details.solve_time) - verify_s,
        objective=float(res.get_optimal_cost()), constraint_violation=violation, solution=wsol,
        extras={"build_time_s": build_s, "snopt_info": int(details.info),
                "verify_time_s": verify_s, "function_time_s": float(sum(solving)),
                "function_calls": len(solving)})


class VerificationClock:
    """When SNOPT's derivative check (Verify level > 0) ended, from the points it asks for:
    the check moves the first point by finite-difference steps (one along a random direction,
    then one coordinate at a time, each about 1e-6 relative), so it is the leading run of calls
    within `RADIUS` (relative) of the first point; the major iterations' steps leave it."""

    RADIUS = 1e-4

    def __init__(self) -> None:
        self.start = 0.0
        self._first: np.ndarray | None = None
        self._checking = True
        self._end = 0.0

    def saw(self, point: np.ndarray) -> bool:
        """Note a call at `point` (at the time of the call, perf_counter); whether it is the
        check's."""
        if self._first is None:
            self._first = point.copy()
        if self._checking:
            scale = 1.0 + np.abs(self._first)
            if np.all(np.abs(point - self._first) <= self.RADIUS * scale):
                self._end = time.perf_counter()
            else:
                self._checking = False
        return self._checking

    def verification_s(self) -> float:
        """Seconds from the solve's start to the check's last call."""
        return max(self._end - self.start, 0.0)


register(SolverBackend(name="snopt", problem_kind="nlp", solve=solve, availability=_availability,
                       settings=(DERIVATIVES, CONSTRAINT_BLOCK_COLUMNS),
                       check_options=lambda s: type_refusal("SNOPT", s.options, SNOPT_TYPES)
                       or nlp_refusal(solve, s)))
