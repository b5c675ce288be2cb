"""Solver backends: JIT builds keep the working directory clean; SNOPT counts iterations."""

import numpy as np
import pytest

from formulations.nlp_builder import NlpBuilder
from solvers.registry import get_solver
from solvers.result import SolverSettings


def test_jit_build_leaves_no_files_in_the_working_directory(tmp_path, monkeypatch):
    # regression: CasADi wrote jit_*.c and compiler objects into the cwd (the repository root)
    monkeypatch.chdir(tmp_path)
    b = NlpBuilder()
    x = b.var("x", 1, lb=-5, ub=5, init=0.0)
    b.cost += (x - 1) ** 2
    prob = b.build("jit-test")
    res = get_solver("ipopt").solve(prob, SolverSettings(jit=True, options={"print_level": 0}))
    assert res.success and abs(res.solution[0] - 1) < 1e-6
    assert list(tmp_path.iterdir()) == []


def test_snopt_reports_its_major_iterations():
    # regression: Drake's result has no iteration count, and every SNOPT row said -1
    b = NlpBuilder()
    x = b.var("x", 2, lb=-5, ub=5, init=0.0)
    b.cost += (x[0] - 1) ** 2 + (x[1] - 2) ** 2
    b.constrain(x[0] ** 2 + x[1] ** 2, lb=-np.inf, ub=1.0)
    res = get_solver("snopt").solve(b.build("snopt-test"), SolverSettings())
    assert res.success and np.hypot(*res.solution) == pytest.approx(1.0, abs=1e-6)
    assert 1 <= res.iterations < 50
