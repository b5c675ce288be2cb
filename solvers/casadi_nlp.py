"""What the NLP backends through CasADi share (solvers/ipopt.py, fatrop.py, sqp.py): the
solve around a CasADi nlpsol, its cache, JIT compilation, objective scaling and the
Gauss-Newton Hessian.

Every backend gets the same NlpProblem and initial guess. The YAML states per solver the
termination tolerance `tol` (mapped to each solver's own option names by its module),
`max_iter` and free-form native `options`. A built solver is cached per process by (backend, options,
problem structure), so trials that differ only in parameters reuse it; its build time is
reported apart from the solve time.
"""
from __future__ import annotations

import contextlib
import os
import tempfile
import time
from typing import Callable, Literal

import casadi as ca
import numpy as np
from pydantic import Field

from solvers.compiled_stages import derivative_functions
from solvers.problems import NlpProblem
from solvers.native_options import nlp_refusal, type_refusal
from solvers.registry import SolverBackend, register
from solvers.result import SolveResult
from solvers.settings import Setting

_CACHE: dict[tuple, ca.Function] = {}
_CARRIES_STATE: set[tuple] = set()  # cached solvers whose next solve depends on their last


JIT = Setting("jit", bool, Field(False, description=(
    "the problem's functions compiled with gcc -O3 before the first solve (JIT_OPTIONS)")))
OBJECTIVE_SCALING = Setting("objective_scaling", Literal["none", "gradient"], Field(
    "none", description="'gradient' scales the objective by IPOPT's gradient-based rule "
    "(objective_scale), for solvers without NLP scaling of their own"))


def forget_stateful_solvers() -> None:
    """Drop the cached solvers that carry state from one trial to the next, so that every
    trial's result is the same alone as in a run (called at the start of each trial)."""
    for key in _CARRIES_STATE:
        _CACHE.pop(key, None)
    _CARRIES_STATE.clear()


JIT_OPTIONS = {"jit": True, "compiler": "shell", "jit_cleanup": True,
               "jit_options": {"flags": ["-O3"], "verbose": False}}


@contextlib.contextmanager
def _jit_directory(jit: bool):
    """With `jit`, one build in a directory of its own for its JIT sources and objects (CasADi
    writes its C file to the working directory and has no option to move it), made where
    temporary files go now (a trial's scratch folder) and removed after the build, whose
    solver has loaded its object by then."""
    if not jit:
        yield
        return
    old = os.getcwd()
    with tempfile.TemporaryDirectory(prefix="stc_cip_jit_") as path:
        os.chdir(path)
        try:
            yield
        finally:
            os.chdir(old)


def _plugin_reason(plugin: str) -> str | None:
    if not ca.has_nlpsol(plugin):
        return f"CasADi {ca.__version__} has no nlpsol plugin {plugin!r}"
    return None


def gauss_newton_hessian(problem: NlpProblem) -> ca.Function:
    """The Hessian of the Lagrangian with the constraints' curvature dropped: lam_f times the
    cost's Hessian (for the least-squares tracking cost this is its Gauss-Newton Hessian, and it
    is positive semi-definite, so the QP stays convex without convexification)."""
    lam_f = ca.SX.sym("lam_f")
    lam_g = ca.SX.sym("lam_g", problem.g.shape[0])
    hess = ca.hessian(problem.f, problem.w)[0]
    return ca.Function("nlp_hess_l", [problem.w, problem.p, lam_f, lam_g], [lam_f * hess])


def bound_violation(values: np.ndarray, lb: np.ndarray, ub: np.ndarray) -> float:
    """Largest amount by which `values` leave [lb, ub] (0 if inside)."""
    if values.size == 0:
        return 0.0
    return float(max(np.max(lb - values), np.max(values - ub), 0.0))


MAX_GRADIENT = 100.0  # IPOPT's nlp_scaling_max_gradient
_GRADIENTS: dict[str, ca.Function] = {}


def objective_scale(problem: NlpProblem, scaling: str) -> float:
    """The factor the objective is multiplied by before the solve: 1 for 'none'; for
    'gradient', IPOPT's gradient-based rule, min(1, 100 / max |grad f(w0)|), for solvers
    without NLP scaling of their own (Fatrop). The solution does not change, the dual
    infeasibility the solver's tolerance is checked against does."""
    if scaling == "none":
        return 1.0
    if problem.structure_key not in _GRADIENTS:
        _GRADIENTS[problem.structure_key] = ca.Function(
            "grad_f", [problem.w, problem.p], [ca.gradient(problem.f, problem.w)])
    grad = np.asarray(_GRADIENTS[problem.structure_key](problem.w0, problem.p_value)).ravel()
    return float(min(1.0, MAX_GRADIENT / max(np.max(np.abs(grad)), 1e-12)))


def make_solve(name: str, option_map: Callable, carries_state: Callable[[dict], bool],
               compiled_derivatives: Callable[[NlpProblem], dict] = derivative_functions):
    """A backend's `solve` for the CasADi plugin that `option_map(tol, max_iter, native,
    time_limit_s, problem) -> (plugin, options)` configures; `carries_state(options)` tells
    whether a solver built with those options gives results that depend on its earlier solves
    (then it is dropped at each trial's start); `compiled_derivatives(problem)` gives the
    plugin's options that hand it the compiled stage derivatives (solvers.compiled_stages)."""
    def solve(problem: NlpProblem, settings, time_limit_s: float | None = None) -> SolveResult:
        plugin, opts = option_map(settings.tol, settings.max_iter, dict(settings.options),
                                  time_limit_s, problem)
        if settings.jit:
            opts.update(JIT_OPTIONS)
        opts.setdefault("calc_lam_p", False)  # the parameters' multipliers: unused, not free
        key = (name, settings.hessian, settings.derivatives, repr(sorted(opts.items(), key=str)), problem.structure_key)
        build_s = 0.0
        if key not in _CACHE:
            t0 = time.perf_counter()
            if settings.hessian == "gauss_newton":
                opts.pop("convexify_strategy", None)
                opts.update(hess_lag=gauss_newton_hessian(problem))
            if settings.derivatives == "compiled_stages":
                opts.update(compiled_derivatives(problem))
            scale = ca.SX.sym("objective_scale")  # a parameter: one build serves every scale
            nlp = {"x": problem.w, "p": ca.vertcat(problem.p, scale), "f": scale * problem.f,
                   "g": problem.g}
            with _jit_directory(settings.jit):
                _CACHE[key] = ca.nlpsol(f"{name}_solver", plugin, nlp, opts)
            if carries_state(opts):
                _CARRIES_STATE.add(key)
            build_s = time.perf_counter() - t0
        solver = _CACHE[key]
        t0 = time.perf_counter()
        scale = objective_scale(problem, settings.objective_scaling)
        args = {"x0": problem.w0, "p": np.r_[problem.p_value, scale], "lbx": problem.lbw,
                "ubx": problem.ubw, "lbg": problem.lbg, "ubg": problem.ubg}
        if problem.lam_x0 is not None:  # multipliers of the scaled problem
            args.update(lam_x0=scale * problem.lam_x0, lam_g0=scale * problem.lam_g0)
        sol = solver(**args)
        wall = time.perf_counter() - t0
        try:
            stats = solver.stats()
        except RuntimeError as exc:  # sqpmethod can fail to report after a failed QP
            stats = {"success": False, "return_status": f"no stats: {exc}".splitlines()[0]}
        w = np.asarray(sol["x"]).ravel()
        g = np.asarray(sol["g"]).ravel()
        violation = max(bound_violation(w, problem.lbw, problem.ubw),
                        bound_violation(g, problem.lbg, problem.ubg))
        status = str(stats.get("return_status"))
        if isinstance(stats.get("return_status"), int):  # Fatrop reports a bare code
            status = f"code {status} ({stats.get('unified_return_status', 'no unified status')})"
            if not stats.get("success") and stats.get("iter_count", 0) >= settings.max_iter:
                status += ", iteration limit reached"
        extras = {"build_time_s": build_s}
        it = stats.get("iterations")
        if isinstance(it, dict) and it.get("inf_du"):
            extras["final_inf_pr"] = float(it["inf_pr"][-1])
            extras["final_inf_du"] = float(it["inf_du"][-1])
        success = bool(stats.get("success", False))
        if settings.real_time_iteration and not success and \
                stats.get("unified_return_status") == "SOLVER_RET_LIMITED" and np.all(np.isfinite(w)):
            success, status = True, f"{status} (accepted: real-time iteration)"
        return SolveResult(
            success=success,
            status=status,
            iterations=int(stats.get("iter_count", -1)),
            wall_time_s=wall,
            solver_time_s=float(stats.get("t_wall_total", wall)),
            objective=float(sol["f"]) / scale,
            constraint_violation=violation,
            solution=w,
            extras={**extras, "objective_scale": scale},
            lam_x=np.asarray(sol["lam_x"]).ravel() / scale,
            lam_g=np.asarray(sol["lam_g"]).ravel() / scale)
    return solve


def register_casadi(name: str, plugin: str, option_map: Callable, settings: tuple[Setting, ...],
                    quiet: dict, carries_state: Callable[[dict], bool] = lambda opts: False,
                    compiled_derivatives: Callable[[NlpProblem], dict] = derivative_functions,
                    option_types: Callable[[], dict[str, str]] = dict) -> None:
    """Register the CasADi NLP backend `name` (nlpsol plugin `plugin`), taking `jit` and
    `settings`; `option_types` gives the solver's options and their types
    (native_options.type_refusal), checked before the probe solve."""
    solve = make_solve(name, option_map, carries_state, compiled_derivatives)
    register(SolverBackend(name=name, problem_kind="nlp", solve=solve,
                           availability=lambda: _plugin_reason(plugin),
                           settings=(JIT, *settings),
                           check_options=lambda s: type_refusal(name, s.options,
                                                                option_types())
                           or nlp_refusal(solve, s),
                           start_trial=forget_stateful_solvers, quiet_options=quiet))
