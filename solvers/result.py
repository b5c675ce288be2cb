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
