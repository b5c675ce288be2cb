"""`ipopt`: IPOPT through CasADi, with MUMPS (HSL's solvers are not on PyPI). IPOPT scales the
objective itself (nlp_scaling_method), so it takes no `objective_scaling`."""
from __future__ import annotations

import re
import subprocess
import sys
from functools import lru_cache

from solvers.casadi_nlp import register_casadi
from solvers.compiled_stages import DERIVATIVES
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


_PRINT_DOCUMENTATION = """
import casadi as ca
x = ca.SX.sym("x")
ca.nlpsol("s", "ipopt", {"x": x, "f": x * x},
          {"ipopt": {"print_options_documentation": "yes", "print_options_mode": "doxygen",
                     "print_advanced_options": "yes", "max_iter": 0}, "print_time": False})(x0=1)
"""


@lru_cache(maxsize=1)
def ipopt_option_types() -> dict[str, str]:
    """IPOPT's options and their types ('integer', 'real', 'string'), from its own option
    documentation, printed in doxygen form by a one-variable solve in a child process (CasADi
    prints it past this process's redirections)."""
    text = subprocess.run([sys.executable, "-c", _PRINT_DOCUMENTATION], capture_output=True,
                          text=True, check=False).stdout
    types = {}
    for block in text.split("\\anchor OPT_")[1:]:
        name, found = block.split("\n", 1)[0].strip(), TYPE.search(block)
        if found:
            types[name] = found.group(1)
    return types


TYPE = re.compile(r"this (integer|real|string) option")


register_casadi("ipopt", "ipopt", ipopt_options, settings=(DERIVATIVES,),
                quiet={"print_level": 0}, option_types=ipopt_option_types)
