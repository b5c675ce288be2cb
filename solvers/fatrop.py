"""`fatrop`: Fatrop through CasADi, the OCP's stage structure detected from the NLP's layout
(formulations.nlp_builder orders it so); it has no NLP scaling of its own, so it may take
`objective_scaling: gradient`."""
from __future__ import annotations

from solvers.casadi_nlp import OBJECTIVE_SCALING, register_casadi
from solvers.compiled_stages import DERIVATIVES, cached_functions
from solvers.problems import NlpProblem

# native options for CasADi's Fatrop interface rather than Fatrop itself: the Lagrangian
# Hessian's blocks made positive definite before Fatrop sees them
INTERFACE_OPTIONS = ("convexify_strategy", "convexify_margin")


def fatrop_options(tol: float, max_iter: int, native: dict, time_limit_s: float | None,
                   problem: NlpProblem) -> tuple[str, dict]:
    interface = {k: native.pop(k) for k in INTERFACE_OPTIONS if k in native}
    fatrop = {"tol": tol, "max_iter": max_iter, "print_level": 5}
    fatrop.update(native)
    return "fatrop", {"fatrop": fatrop, "structure_detection": "auto",
                      "equality": problem.equality, "print_time": False, "record_time": True,
                      **interface}


register_casadi("fatrop", "fatrop", fatrop_options, settings=(OBJECTIVE_SCALING, DERIVATIVES),
                quiet={"print_level": 0}, compiled_derivatives=cached_functions)
