"""The hybrid MIQP baseline: tracking a straight nominal push, mode choices with known
answers, and backends / condensed form agreeing on the optimum."""
import warnings

import numpy as np
import pytest

from formulations.pusher_slider.miqp import QsMiqpFormulation, build_hybrid_miqp, condense, linearise
from formulations.pusher_slider.model import SliderParams, dynamics
from formulations.pusher_slider.scene import PushingLimits, TrackingWeights
from solvers.registry import get_solver, unavailable_reason
from solvers.config import SolverConfig

P, LIM = SliderParams(), PushingLimits()
N, H = 35, 0.1
W = TrackingWeights(q=(30, 30, 1, 0), q_n=(6000, 6000, 200, 0), r=(0.5, 0.5, 0.005))
HYB = QsMiqpFormulation(kind="qs_miqp", sections=(1, 5, 5, 5, 5, 5, 5, 4), mode_weights=(0, .1, .1, .1, .1, .1, .1, .1),
                     big_m_force=0.6, big_m_velocity=0.2)


def nominal(fn=0.3, ft=0.0, dpy=0.0, py0=0.0):
    """Euler-consistent nominal trajectory for constant inputs."""
    u = np.tile([[fn], [ft], [dpy]], (1, N))
    x = np.zeros((4, N + 1))
    x[3, 0] = py0
    for k in range(N):
        x[:, k + 1] = x[:, k] + H * np.array(dynamics(x[:, k], u[:, k], P, np))
    return x, u


def solve(x0, x_nom, u_nom, weights=W, hybrid=HYB, solver="scip", options=None):
    """Solve one MIQP; SCIP at its default tolerances unless `options` says otherwise."""
    miqp = build_hybrid_miqp(P, LIM, weights, hybrid, H, x0, x_nom, u_nom)
    gap = {} if solver == "daqp" else {"mip_gap": 1e-6}  # DAQP's branch and bound is exact
    res = get_solver(solver).solve(miqp, SolverConfig(name=solver, options=options or {}, **gap),
                                   60)
    assert res.success, res.status
    return res, miqp.decode(res.solution)


def test_condensed_dynamics_equal_rollout_of_linearisation():
    x_nom, u_nom = nominal(ft=0.05)
    a, b, r = linearise(P, H, x_nom, u_nom)
    rng = np.random.default_rng(0)
    dx0, du = rng.normal(size=4) * 1e-3, rng.normal(size=(3, N)) * 1e-2
    g, e = condense(a, b, r, dx0)
    dx = [dx0]
    for k in range(N):
        dx.append(a[k] @ dx[-1] + b[k] @ du[:, k] + r[k])
    np.testing.assert_allclose(g @ du.ravel(order="F") + e, np.concatenate(dx), atol=1e-12)


def test_on_nominal_the_optimum_is_the_nominal_and_sticking():
    x_nom, u_nom = nominal()
    res, sol = solve(x_nom[:, 0], x_nom, u_nom)
    assert res.objective == pytest.approx(0.0, abs=1e-7)
    np.testing.assert_allclose(sol["u"], u_nom, atol=1e-5)
    assert np.all(sol["modes"] == 0)


def test_tracks_straight_nominal_push_from_offset_start():
    x_nom, u_nom = nominal()
    x0 = x_nom[:, 0] + np.array([0.0, 0.01, 0.0, 0.0])
    res, sol = solve(x0, x_nom, u_nom)
    start_err = abs(sol["x"][1, 0] - x_nom[1, 0])
    end_err = np.hypot(*(sol["x"][:2, -1] - x_nom[:2, -1]))
    assert start_err == pytest.approx(0.01) and end_err < 0.2 * start_err
    assert np.all(sol["u"][0] >= -1e-9)
    assert np.all(np.abs(sol["u"][1]) <= P.mu_pusher * sol["u"][0] + 1e-7)


@pytest.mark.parametrize("dpy, mode", [(0.02, 1), (-0.02, 2)])
def test_sliding_nominal_with_costly_deviation_picks_that_sliding_mode(dpy, mode):
    x_nom, u_nom = nominal(ft=np.sign(dpy) * P.mu_pusher * 0.3, dpy=dpy, py0=-0.01 * np.sign(dpy))
    heavy = TrackingWeights(q=W.q, q_n=W.q_n, r=(0.5, 0.5, 1e4))
    _, sol = solve(x_nom[:, 0], x_nom, u_nom, weights=heavy)
    assert np.all(sol["modes"] == mode)


def test_condensed_and_full_forms_and_backends_agree_on_the_optimum():
    # SCIP's default feasibility tolerance (1e-6) on the epigraph of the quadratic objective
    # gave optima up to 0.3% apart between the two forms here; at 1e-9 it matches Gurobi.
    x_nom, u_nom = nominal(ft=0.03)
    x0 = x_nom[:, 0] + np.array([0.005, -0.01, 0.1, 0.01])
    full, full_sol = solve(x0, x_nom, u_nom)
    cond_hyb = HYB.model_copy(update={"condensed": True})
    tight = {"numerics/feastol": 1e-9, "numerics/dualfeastol": 1e-9}
    cond, cond_sol = solve(x0, x_nom, u_nom, hybrid=cond_hyb, options=tight)
    assert cond.objective == pytest.approx(full.objective, rel=5e-3)
    np.testing.assert_array_equal(cond_sol["modes"], full_sol["modes"])
    if unavailable_reason("gurobi") is None:
        gur, gur_sol = solve(x0, x_nom, u_nom, hybrid=cond_hyb, solver="gurobi")
        assert gur.objective == pytest.approx(cond.objective, rel=1e-6)
        np.testing.assert_array_equal(gur_sol["modes"], cond_sol["modes"])
        with pytest.raises(RuntimeError, match="pip licence allows 200 variables"):
            solve(x0, x_nom, u_nom, solver="gurobi")
    for hybrid in (HYB, cond_hyb):  # DAQP on the same matrices, both forms
        daqp, daqp_sol = solve(x0, x_nom, u_nom, hybrid=hybrid, solver="daqp")
        assert daqp.objective == pytest.approx(cond.objective, rel=1e-5)
        np.testing.assert_array_equal(daqp_sol["modes"], cond_sol["modes"])
        assert daqp.constraint_violation < 1e-6


def test_a_scip_stop_on_the_declared_gap_is_an_optimum_without_cvxpys_warning():
    # cvxpy maps SCIP's `gaplimit` to optimal_inaccurate and warns "may be inaccurate"
    x_nom, u_nom = nominal(ft=0.03)
    x0 = x_nom[:, 0] + np.array([0.005, -0.01, 0.1, 0.01])
    cond_hyb = HYB.model_copy(update={"condensed": True})
    tight = {"numerics/feastol": 1e-9, "numerics/dualfeastol": 1e-9}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        res, _ = solve(x0, x_nom, u_nom, hybrid=cond_hyb, options=tight)
    assert res.extras["scip_status"] == "gaplimit"  # the case under test
    assert res.success and res.status == "optimal" and res.extras["mip_gap"] <= 1e-6


def test_daqp_needs_the_hessian_regularisation_and_reports_its_failure_without_it():
    # zero curvature along the binaries and the unweighted py states: DAQP needs a PD Hessian
    x_nom, u_nom = nominal(ft=0.03)
    x0 = x_nom[:, 0] + np.array([0.005, -0.01, 0.1, 0.01])
    miqp = build_hybrid_miqp(P, LIM, W, HYB, H, x0, x_nom, u_nom)
    bare = get_solver("daqp").solve(miqp, SolverConfig(name="daqp", options={"hessian_regularisation": 0.0}))
    assert not bare.success and bare.solution.size == 0 and "exit flag" in bare.status
    assert get_solver("daqp").solve(miqp, SolverConfig(name="daqp")).success
