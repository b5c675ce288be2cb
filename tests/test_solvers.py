"""Solver backends: JIT builds keep the working directory clean; SNOPT counts iterations and
takes a valueless native option; the SQP backend with a Gauss-Newton Hessian and HPIPM
converges, and runs real-time iterations; Fatrop with IPOPT's objective scaling converges where
it stalled."""
from types import SimpleNamespace

import numpy as np
import pytest

from formulations.nlp_builder import NlpBuilder
from solvers.registry import get_solver
from solvers.config import SolverConfig


def test_jit_build_leaves_no_files_in_the_working_directory(tmp_path, monkeypatch):
    # regression: CasADi wrote jit_*.c and compiler objects into the cwd (the repository root)
    monkeypatch.chdir(tmp_path)
    b = NlpBuilder()
    x = b.var("x", 1, lb=-5, ub=5, init=0.0)
    b.cost += (x - 1) ** 2
    prob = b.build("jit-test")
    res = get_solver("ipopt").solve(prob, SolverConfig(name="ipopt", jit=True, options={"print_level": 0}))
    assert res.success and abs(res.solution[0] - 1) < 1e-6
    assert list(tmp_path.iterdir()) == []


def test_jit_builds_in_one_process_survive_the_trials_scratch_folders(tmp_path):
    """regression: the JIT directory was made once per process, in the first trial's scratch
    folder; that folder goes when its trial ends, and the next trial's JIT build in the same
    process failed (FileNotFoundError), as the second JIT condition of a run did."""
    from pipeline.trial import scratch_folder
    for k in range(2):
        b = NlpBuilder()
        x = b.var("x", 1, lb=-5, ub=5, init=0.0)
        b.cost += (x - k) ** 2 + x ** 4
        spec = SimpleNamespace(out_dir=str(tmp_path), condition_name=f"jit{k}", trial=0)
        with scratch_folder(spec):
            res = get_solver("ipopt").solve(b.build(f"jit-scratch-{k}"), SolverConfig(
                name="ipopt", jit=True, options={"print_level": 0}))
        assert res.success, res.status


def _nearest_point_on_the_unit_disc(name: str):
    """min |x - (1, 2)|^2 subject to |x| <= 1: the solution is on the circle."""
    b = NlpBuilder()
    x = b.var("x", 2, lb=-5, ub=5, init=0.0)
    b.cost += (x[0] - 1) ** 2 + (x[1] - 2) ** 2
    b.constrain(x[0] ** 2 + x[1] ** 2, lb=-np.inf, ub=1.0)
    return b.build(name)


def test_snopt_reports_its_major_iterations():
    # regression: Drake's result has no iteration count, and every SNOPT row said -1
    res = get_solver("snopt").solve(_nearest_point_on_the_unit_disc("snopt-test"), SolverConfig(name="snopt", ))
    assert res.success and np.hypot(*res.solution) == pytest.approx(1.0, abs=1e-6)
    assert 1 <= res.iterations < 50


def test_snopt_times_its_derivative_check_and_its_evaluations_apart():
    """With Verify level 3 the finite-difference check's calls are the check's time, not the
    solve's: the solve's evaluations are fewer than all of them and take part of its wall;
    with no check every evaluation is the solve's."""
    problem = _nearest_point_on_the_unit_disc("snopt-verify")
    plain = get_solver("snopt").solve(problem, SolverConfig(name="snopt"))
    checked = get_solver("snopt").solve(problem, SolverConfig(
        name="snopt", options={"Verify level": 3}))
    assert plain.extras["verify_time_s"] == 0.0 and checked.extras["verify_time_s"] > 0.0
    assert plain.iterations == checked.iterations
    for res in (plain, checked):
        assert 0 < res.extras["function_time_s"] <= res.wall_time_s
    assert plain.extras["function_calls"] - 2 <= checked.extras["function_calls"] <= \
        plain.extras["function_calls"]


@pytest.mark.parametrize("options, pivoting", [({}, "LU partial  pivoting"),
                                               ({"LU rook pivoting": 0}, "LU rook     pivoting")])
def test_a_snopt_native_option_without_a_value_reaches_snopt(capsys, options, pivoting):
    # table1_friction's snopt_*_lu_rook columns name SNOPT's valueless option with a 0, as
    # Drake's SetOption needs a value: SNOPT's print file (the trial log) shows it took effect
    res = get_solver("snopt").solve(_nearest_point_on_the_unit_disc("snopt-options"),
                                    SolverConfig(name="snopt", options=options))
    assert res.success
    assert pivoting in capsys.readouterr().out


def _planning_problem(goal=(0.15, 0.02, 0.1), n=20):
    from formulations.friction import STCFriction
    from formulations.pusher_slider.model import SliderParams
    from formulations.pusher_slider.nlp import build_pushing_nlp
    from formulations.pusher_slider.scene import PushingLimits, TrackingWeights
    weights = TrackingWeights(q=(30, 30, 1, 0), q_n=(6000, 6000, 200, 0), r=(0.5, 0.5, 0.005))
    friction = STCFriction(kind="stc", form="smooth", eps=1e-2, slack_weight=1000.0)
    return build_pushing_nlp(SliderParams(), PushingLimits(), weights, friction, 0.1,
                             np.zeros(4), np.linspace(np.zeros(4), [*goal, 0.0], n + 1).T)


SQP_HPIPM = {"qpsol": "hpipm", "print_iteration": False, "print_header": False,
             "print_status": False}


def test_sqp_with_gauss_newton_and_hpipm_reaches_the_ipopt_optimum():
    # regression: sqpmethod with OSQP and an eigen-clipped exact Hessian failed on every
    # planning problem; with the cost's Hessian and HPIPM it converges from the static guess
    prob = _planning_problem()
    ipopt = get_solver("ipopt").solve(prob, SolverConfig(name="ipopt", options={"print_level": 0}))
    sqp = get_solver("sqp").solve(prob, SolverConfig(name="sqp", max_iter=100, hessian="gauss_newton",
                                                       options=SQP_HPIPM))
    assert ipopt.success and sqp.success, sqp.status
    assert sqp.objective == pytest.approx(ipopt.objective, rel=1e-3)
    assert sqp.constraint_violation < 1e-6


def test_real_time_iteration_accepts_the_iteration_limit():
    prob = _planning_problem()
    settings = SolverConfig(name="sqp", max_iter=1, hessian="gauss_newton", options=SQP_HPIPM)
    plain = get_solver("sqp").solve(prob, settings)
    rti = get_solver("sqp").solve(prob, settings.model_copy(update={"real_time_iteration": True}))
    assert not plain.success and plain.iterations == 1
    assert rti.success and "accepted: real-time iteration" in rti.status
    np.testing.assert_allclose(rti.solution, plain.solution)


def test_gauss_newton_and_real_time_iteration_are_sqp_only():
    for setting in ({"hessian": "gauss_newton"}, {"real_time_iteration": True}):
        with pytest.raises(ValueError, match="'sqp' only"):
            SolverConfig(name="ipopt", **setting)


def test_objective_scale_follows_ipopts_gradient_rule():
    from solvers.casadi_nlp import objective_scale
    b = NlpBuilder()
    x = b.var("x", 2, init=0.0)
    b.cost += 1000 * x[0] + 5 * x[1] ** 2
    prob = b.build("scale-test")
    assert objective_scale(prob, "none") == 1.0
    assert objective_scale(prob, "gradient") == pytest.approx(0.1)  # 100 / max |grad| = 100 / 1000


def test_fatrop_with_objective_scaling_converges_where_unscaled_stalls():
    # regression: Fatrop has no NLP scaling; on this sliding plan (N = 35, slack weight 1000)
    # it stalled at its iteration limit, IPOPT (which scales the objective) did not
    prob = _planning_problem(goal=(0.1768, 0.045, -0.2135), n=35)
    ipopt = get_solver("ipopt").solve(prob, SolverConfig(name="ipopt", options={"print_level": 0}))
    fatrop = SolverConfig(name="fatrop", tol=1e-4, max_iter=500, options={"print_level": 0})
    stalled = get_solver("fatrop").solve(prob, fatrop)
    scaled = get_solver("fatrop").solve(prob, fatrop.model_copy(update={"objective_scaling": "gradient"}))
    assert ipopt.success and not stalled.success and stalled.iterations > 400
    assert scaled.success and scaled.extras["objective_scale"] < 1
    # the objective and multipliers come back in the problem's own units
    assert scaled.objective == pytest.approx(ipopt.objective, rel=0.02)
    lam = np.abs(ipopt.lam_g).max()
    assert np.abs(scaled.lam_g).max() == pytest.approx(lam, rel=0.1)


def test_fatrops_interface_options_reach_casadis_interface_not_fatrop():
    """convexify_strategy is an option of CasADi's Fatrop interface; handed to Fatrop itself
    it is refused at the solve ("Fatrop option not supported")."""
    prob = _planning_problem()
    settings = SolverConfig(name="fatrop", max_iter=300, options={
        "print_level": 0, "convexify_strategy": "eigen-clip", "convexify_margin": 1e-6})
    res = get_solver("fatrop").solve(prob, settings)
    assert res.iterations > 0 and np.all(np.isfinite(res.solution))


def test_ipopt_refuses_a_second_objective_scaling():
    with pytest.raises(ValueError, match="scales the objective itself"):
        SolverConfig(name="ipopt", objective_scaling="gradient")
