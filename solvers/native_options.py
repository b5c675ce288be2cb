"""Native solver options checked against each solver's own option list before any trial runs.

NLP solvers (IPOPT, Fatrop, CasADi's SQP and its QP solvers, SNOPT through Drake) read their
options when they are built or first called, so the check solves a two-stage probe OCP with the
condition's settings through the backend itself and reports what the solver refused. The MIQP
solvers expose their lists directly: SCIP's parameter table, Gurobi's setParam, DAQP's
keyword arguments.
"""
from __future__ import annotations

import contextlib
import ctypes
import inspect
import io
import json
import os
import re
import sys
import tempfile
from functools import lru_cache

import casadi as ca
import numpy as np

from solvers.problems import NlpProblem
from solvers.settings import SolverSettings

REFUSAL = re.compile(r"No such|Unknown|not supported|Invalid|not recognized|not a valid|"
                     r"Error setting|must be|Unable to set", re.IGNORECASE)


@contextlib.contextmanager
def captured_output():
    """Collect what this process prints into a list of lines: at the file descriptors 1 and 2
    (C libraries) and through sys.stdout / sys.stderr (CasADi prints through Python's)."""
    lines: list[str] = []
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    text = io.StringIO()
    with tempfile.TemporaryFile(mode="w+") as tmp:
        os.dup2(tmp.fileno(), 1)
        os.dup2(tmp.fileno(), 2)
        try:
            with contextlib.redirect_stdout(text), contextlib.redirect_stderr(text):
                yield lines
        finally:
            ctypes.CDLL(None).fflush(None)
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            os.close(saved[0])
            os.close(saved[1])
            tmp.seek(0)
            lines += tmp.read().splitlines() + text.getvalue().splitlines()


def _reason(text: str) -> str:
    """The line of a solver's error text that says what it refused, without source paths."""
    lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
    hits = [ln for ln in lines if REFUSAL.search(ln)]
    line = (hits or lines or ["(no message)"])[0]
    return re.sub(r"^.*?\.(cpp|hpp|c|h):\d+:\s*", "", line)


@lru_cache(maxsize=1)
def probe_problem() -> NlpProblem:
    """A two-stage OCP, w = [x0, u0, x1, u1, x2] with x_{k+1} = x_k + u_k, x0 = p, |u| <= 1 and
    a quadratic cost, laid out as Fatrop's structure detection expects (each stage's gap
    constraint, then its path constraints), for solvers to read their options on."""
    x0, u0, x1, u1, x2 = (ca.SX.sym(n) for n in ("x0", "u0", "x1", "u1", "x2"))
    p = ca.SX.sym("x_init")
    w = ca.vertcat(x0, u0, x1, u1, x2)
    g = ca.vertcat(x1 - x0 - u0, x0 - p, x2 - x1 - u1)
    inf = np.inf
    return NlpProblem(
        w=w, p=p, p_value=np.ones(1), structure_key="native-option-probe",
        f=x0 ** 2 + u0 ** 2 + x1 ** 2 + u1 ** 2 + x2 ** 2, g=g,
        lbw=np.array([-inf, -1.0, -inf, -1.0, -inf]), ubw=np.array([inf, 1.0, inf, 1.0, inf]),
        lbg=np.zeros(3), ubg=np.zeros(3), w0=np.zeros(5), equality=[True] * 3,
        decode=lambda v: {"w": np.asarray(v)}, var_index={"w": [(0, 5)]},
        param_shapes={"x_init": (1, 1)}, row_groups={})


KINDS = {"integer": "an integer", "real": "a number", "string": "a string"}


def type_refusal(solver: str, options: dict, types: dict[str, str]) -> str | None:
    """The first of `options` whose value is not of the type the solver's own list (`types`:
    name -> 'integer', 'real' or 'string') gives it; options the list lacks are left to the
    solver."""
    for name, value in options.items():
        kind = types.get(name)
        number = isinstance(value, (int, float)) and not isinstance(value, bool)
        ok = {"integer": number and isinstance(value, int), "real": number,
              "string": isinstance(value, str), None: True}[kind]
        if not ok:
            return (f"{solver} option {name!r} takes {KINDS[kind]}, got {value!r} "
                    f"({type(value).__name__})")
    return None


def nlp_refusal(solve, settings: SolverSettings) -> str | None:
    """Solve the probe with `settings` (nothing compiled) through a backend's `solve`; what it
    refused."""
    settings = settings.model_copy(update={"jit": False, "derivatives": "symbolic"})
    with captured_output() as out:
        try:
            solve(probe_problem(), settings, None)
            error = None
        except Exception as exc:  # the solver's own refusal, whatever its type
            error = str(exc)
    said = [ln for ln in out if REFUSAL.search(ln)]
    if error is None and not said:
        return None
    return "; ".join(dict.fromkeys(([_reason(error)] if error else []) +
                                   [_reason(ln) for ln in said[:2]]))


def scip_refusal(settings: SolverSettings) -> str | None:
    import pyscipopt
    model = pyscipopt.Model()
    model.hideOutput()
    known = model.getParams()
    for name, value in settings.options.items():
        if name not in known:
            return f"SCIP has no parameter {name!r} (its {len(known)} parameters: see " \
                   "scip --help or Model.getParams())"
        try:
            model.setParam(name, value)
        except (ValueError, TypeError, KeyError, LookupError) as exc:
            return f"SCIP refuses {name} = {value!r}: {exc}"
    return None


def gurobi_refusal(settings: SolverSettings) -> str | None:
    import gurobipy as gp
    with gp.Env(params={"OutputFlag": 0}) as env, gp.Model(env=env) as model:
        for name, value in settings.options.items():
            try:
                model.setParam(name, value)
            except (gp.GurobiError, TypeError, ValueError) as exc:
                return f"Gurobi refuses {name} = {value!r}: {exc}"
    return None


def keyword_refusal(function, settings: SolverSettings, own: set[str],
                    set_by_backend: set[str]) -> str | None:
    """Options passed as keyword arguments to `function`, apart from those the backend sets
    itself, plus the backend's `own`."""
    params = inspect.signature(function).parameters
    known = {n for n, p in params.items()
             if p.default is not inspect.Parameter.empty} - set_by_backend | own
    unknown = sorted(set(settings.options) - known)
    if unknown:
        return f"unknown option {unknown[0]!r}; known: {', '.join(sorted(known))}"
    return None


_MEMO: dict[tuple[str, str], str | None] = {}


def refusal(backend, settings: SolverSettings) -> str | None:
    """Why `backend` refuses the native options of `settings` (None if it takes them);
    remembered per backend and options for the process."""
    if backend.check_options is None or not settings.options:
        return None
    key = (backend.name, json.dumps(settings.model_dump(), sort_keys=True, default=str))
    if key not in _MEMO:
        why = backend.check_options(settings)
        _MEMO[key] = None if why is None else \
            f"{why} (options given: {', '.join(_dotted_keys(settings.options))})"
    return _MEMO[key]


def _dotted_keys(options: dict, prefix: str = "") -> list[str]:
    out = []
    for k, v in options.items():
        out += _dotted_keys(v, f"{prefix}{k}.") if isinstance(v, dict) and v else [prefix + k]
    return out
