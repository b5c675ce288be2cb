"""The one result type every solver backend returns."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class SolveResult:
    """Outcome of one solve. Times in s; `solution` is the primal vector in the problem's order.

    `extras` holds backend-specific figures (MIP gap, whether a time limit cut the solve, dual
    infeasibility, ...), stored with the trial. `lam_x`, `lam_g` are the multipliers of the
    variable bounds and constraints where the backend reports them (for warm starts).
    """

    success: bool
    status: str
    iterations: int
    wall_time_s: float
    solver_time_s: float
    objective: float
    constraint_violation: float
    solution: np.ndarray
    extras: dict = field(default_factory=dict)
    lam_x: np.ndarray | None = None
    lam_g: np.ndarray | None = None


@dataclass(frozen=True)
class SolverSettings:
    """Settings every backend reads: NLP tolerance and iteration limit, relative MIP gap,
    whether to JIT-compile the problem's functions (CasADi backends, gcc -O3), the Hessian the
    SQP backend uses ('exact', or 'gauss_newton': the cost's Hessian alone, constraint
    curvature dropped), whether a solve stopped by `max_iter` counts as a success with its last
    iterate (`real_time_iteration`: the SQP backend run for a fixed number of iterations per
    control step), the objective scaling a solver without its own gets ('none', or 'gradient':
    IPOPT's gradient-based rule, see solvers.casadi_nlp.objective_scale), and native options
    passed to the solver unchanged."""

    tol: float = 1e-6
    max_iter: int = 1000
    mip_gap: float = 1e-4
    jit: bool = False
    hessian: str = "exact"
    real_time_iteration: bool = False
    objective_scaling: str = "none"
    options: dict = field(default_factory=dict)


# settings only some backends support (SolverBackend.optional_settings), with their defaults
OPTIONAL_SETTINGS = {"hessian": "exact", "real_time_iteration": False, "objective_scaling": "none"}


def optional_settings_used(settings) -> list[str]:
    """The optional settings that `settings` (SolverSettings, or the YAML's solver config, which
    has the same names) moves away from their defaults."""
    return [k for k, default in OPTIONAL_SETTINGS.items() if getattr(settings, k) != default]
