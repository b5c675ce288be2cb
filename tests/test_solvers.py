"""Solver backends: JIT builds keep the working directory clean."""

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
