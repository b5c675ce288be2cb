"""A problem repeated from a stage template (NlpBuilder.repeat) and its derivatives assembled
from the stage's compiled ones (solvers.compiled_stages): the same values as CasADi's own."""
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from formulations.nlp_builder import NlpBuilder
from pipeline.config import load_experiment
from pipeline.runner import run_experiment
from solvers import compiled_stages
from solvers.compiled_stages import compile_stages, derivative_functions
from solvers.registry import get_solver
from solvers.config import SolverConfig

ROOT = Path(__file__).resolve().parents[1]
H, N = 0.1, 4


def _stage(b: NlpBuilder, x_k, x_next, u) -> None:
    """A pendulum-like step, nonlinear in both states, and a cost on both, so consecutive
    copies' Hessians overlap at the state they share."""
    b.equal(x_next - x_k - H * ca.vertcat(x_k[1] * x_next[1], ca.sin(x_k[0]) + u), tag="step")
    b.at_most(x_next[0] ** 2 + u ** 2 - 4.0)
    b.cost += ca.sumsqr(x_next) + u ** 2 + x_k[0] ** 4 + x_k[0] * x_next[1]


def _gap_stage(t: NlpBuilder) -> None:
    """The same kind of step in Fatrop's form: the input, then the next state closed by a gap
    row, every other row a function of the stage's own state and input."""
    x_k = t.var("x", 2, lb=-5, ub=5)
    u = t.var("u", 1, lb=-1.5, ub=1.5, init=0.1)
    x_next = t.var("x", 2, lb=-5, ub=5)
    t.gap(x_next - x_k - H * ca.vertcat(x_k[1] * u, ca.sin(x_k[0]) + u))
    t.at_most(x_k[0] ** 2 + u ** 2 - 4.0)
    t.cost += ca.sumsqr(x_k) * u ** 2 + u ** 2 + x_k[0] ** 4


def _toy(key: str, repeated: bool = True, gaps: bool = False):
    b = NlpBuilder()
    x_init = b.param("x_init", np.zeros(2))
    x_k = b.var("x", 2, lb=-5, ub=5)
    b.equal(x_k - x_init, tag="initial_state")
    if repeated:
        t = NlpBuilder()
        t.param("x_init", np.zeros(2))
        if gaps:
            _gap_stage(t)
        else:
            tx, tn = t.var("x", 2, lb=-5, ub=5), t.var("x", 2, lb=-5, ub=5)
            _stage(t, tx, tn, t.var("u", 1, lb=-1.5, ub=1.5, init=0.1))
        template = t.build("toy stage" + " gaps" * gaps)
    for _ in range(N):
        if repeated:
            x_k = b.repeat(template, {"x": [x_k]})["x"][1]
        else:
            x_next = b.var("x", 2, lb=-5, ub=5)
            u = b.var("u", 1, lb=-1.5, ub=1.5, init=0.1)
            _stage(b, x_k, x_next, u)
            x_k = x_next
        b.end_stage()
    b.equal(x_k[1] + x_k[1] ** 3, tag="terminal")
    b.cost += 3.0 * x_k[0] ** 2
    return b.build(structure_key=key).with_values({"x_init": np.array([0.5, -0.2])})


@pytest.fixture(autouse=True)
def _own_cache(tmp_path, monkeypatch):
    monkeypatch.setenv(compiled_stages.CACHE_ENV, str(tmp_path / "compiled"))


def test_repeat_gives_the_problem_written_out_stage_by_stage():
    rep, inline = _toy("toy repeat"), _toy("toy inline", repeated=False)
    assert rep.stages is not None and inline.stages is None
    assert rep.stages.blocks[0].w_index.shape == (N, 5)
    rng = np.random.default_rng(0)
    w = rng.standard_normal(rep.w.shape[0])
    for prob in (rep, inline):
        prob.values = ca.Function("v", [prob.w, prob.p], [prob.g, prob.f])(w, prob.p_value)
    for a, b in zip(rep.values, inline.values):
        np.testing.assert_allclose(np.array(a), np.array(b), rtol=1e-14)
    for name in ("lbw", "ubw", "lbg", "ubg", "w0"):
        np.testing.assert_array_equal(getattr(rep, name), getattr(inline, name))
    assert rep.var_index == inline.var_index
    assert {k: [r.tolist() for r in v] for k, v in rep.row_groups.items()} == \
        {k: [r.tolist() for r in v] for k, v in inline.row_groups.items()}


def test_assembled_derivatives_equal_casadis_own():
    prob = _toy("toy derivatives")
    d = derivative_functions(prob)
    rng = np.random.default_rng(1)
    w, lam_g = rng.standard_normal(prob.w.shape[0]), rng.standard_normal(prob.g.shape[0])
    scale, lam_f = 0.3, 0.7
    lg, lf = ca.SX.sym("lg", prob.g.shape[0]), ca.SX.sym("lf")
    ref = ca.Function("ref", [prob.w, prob.p, lf, lg], [
        prob.g, ca.jacobian(prob.g, prob.w), prob.f, ca.gradient(prob.f, prob.w),
        ca.triu(ca.hessian(lf * prob.f + ca.dot(lg, prob.g), prob.w)[0])])
    g, jac, f, grad, hess = (np.array(v) for v in ref(w, prob.p_value, scale * lam_f, lam_g))
    p = np.r_[prob.p_value, scale]
    g2, jac2 = (np.array(v) for v in d["jac_g"](w, p))
    np.testing.assert_array_equal(np.array(d["cache"]["nlp_g"](w, p)), g2)
    f2, grad2 = (np.array(v) for v in d["grad_f"](w, p))
    hess2 = d["hess_lag"](w, p, lam_f, lam_g)
    assert hess2.sparsity().is_triu()
    np.testing.assert_allclose(g2, g, atol=1e-12)
    np.testing.assert_allclose(jac2, jac, atol=1e-12)
    np.testing.assert_allclose(f2, scale * f, rtol=1e-12)
    np.testing.assert_allclose(grad2, scale * grad, atol=1e-12)
    np.testing.assert_allclose(np.array(hess2), hess, atol=1e-12)
    # the state x_1 is shared by copies 0 and 1, and both give it curvature: the overlap is
    # summed, not one copy's entry kept
    block = prob.stages.blocks[0]
    lz = ca.SX.sym("lz", block.g.shape[0])
    stage_hess = ca.Function("h", [block.z, block.p, lz], [
        ca.hessian(scale * lam_f * block.f + ca.dot(lz, block.g), block.z)[0]])
    x1 = prob.var_index["x"][1][0]
    parts = [np.array(stage_hess(w[block.w_index[k]], prob.p_value,
                                 lam_g[block.g_rows[k]]))[j, j]
             for k, j in ((0, list(block.w_index[0]).index(x1)),
                          (1, list(block.w_index[1]).index(x1)))]
    assert min(abs(v) for v in parts) > 0.1
    assert hess2[x1, x1] == pytest.approx(sum(parts))


def test_the_library_is_compiled_once_and_then_taken_from_the_cache(monkeypatch):
    prob = _toy("toy cache")
    compile_stages(prob)
    libraries = list(compiled_stages.cache_dir().glob("stages_*.so"))
    assert len(libraries) == 1

    def no_compiler(*args, **kwargs):
        raise AssertionError(f"compiled again: {args}")
    monkeypatch.setattr(compiled_stages.subprocess, "run", no_compiler)
    compile_stages(_toy("toy cache, another process"))
    assert list(compiled_stages.cache_dir().glob("stages_*.so")) == libraries


def test_a_templates_gap_rows_are_gaps_of_every_stage_ahead_of_its_path_rows():
    """What Fatrop's structure detection reads: per stage its gap-closing rows, then the
    rows of that stage's state and input (the first stage's initial state among them)."""
    prob = _toy("toy gap rows", gaps=True)
    gaps, paths = prob.row_groups["gap"], prob.row_groups["path"]
    assert len(gaps) == N and all(rows.size == 2 for rows in gaps)
    for k in range(N):
        assert gaps[k].max() < paths[k].min()
        assert k == 0 or gaps[k].min() > paths[k - 1].max()
    assert all(prob.equality[r] for rows in gaps for r in rows)
    # a copy's rows are in its template's order (the compiled stage's rows): gap, then path
    block = prob.stages.blocks[0]
    assert [list(rows) for rows in block.g_rows] == \
        [[*gaps[k], *paths[k][-1:]] for k in range(N)]


@pytest.mark.parametrize("solver, tol, gaps", [("ipopt", 1e-10, False), ("snopt", 1e-8, False),
                                               ("fatrop", 1e-9, True)])
def test_a_solve_with_compiled_stages_finds_the_symbolic_solution(solver, tol, gaps):
    """The same solution; Fatrop, which takes the derivatives as its function cache (with the
    Lagrangian's gradient and full Hessian), on a problem in its stage-structured form."""
    backend = get_solver(solver)
    if backend.availability() is not None:
        pytest.skip(backend.availability())
    prob = _toy(f"toy solve {solver}", gaps=gaps)
    symbolic = backend.solve(prob, SolverConfig(name=solver, tol=tol))
    compiled = backend.solve(prob, SolverConfig(name=solver, tol=tol,
                                                derivatives="compiled_stages"))
    assert symbolic.success and compiled.success, (symbolic.status, compiled.status)
    np.testing.assert_allclose(compiled.solution, symbolic.solution, atol=1e-6)


def test_compiled_stages_is_refused_where_it_cannot_apply():
    with pytest.raises(ValueError, match="jit and derivatives: compiled_stages"):
        SolverConfig(name="ipopt", jit=True, derivatives="compiled_stages")
    with pytest.raises(ValueError, match="derivatives 'compiled_stages' is supported by solver"):
        SolverConfig(name="sqp", derivatives="compiled_stages")
    with pytest.raises(ValueError, match="built from a stage template"):
        derivative_functions(_toy("toy inline, no template", repeated=False))


def test_a_run_compiles_before_its_trials_not_within_them(tmp_path, capfd):
    """The runner's prepare step compiles a condition's stage once, in its own process; the
    trial (in the sandbox) finds it in the cache, so the compile is not in its time limit."""
    exp = load_experiment(ROOT / "experiments" / "table1_friction.yaml")
    run_experiment(exp, tmp_path / "results", only="ipopt_cc", trials=1, quiet=True)
    assert "compiling one stage's derivatives" in capfd.readouterr().err
    assert len(list(compiled_stages.cache_dir().glob("stages_*.so"))) == 1
    log = (tmp_path / "results" / "logs" / "ipopt_cc__trial0000.log").read_text()
    assert "EXIT: " in log and "compiling" not in log
