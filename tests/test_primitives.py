"""STC and CC primitives: feasible sets checked point by point, and a tiny solve."""
import casadi as ca
import numpy as np
import pytest

from formulations.complementarity import add_complementarity
from formulations.nlp_builder import NlpBuilder
from formulations.stc import add_stc, smooth_max0


def feasible(form, g_val, c_val, slack=0.0, eps=1e-2):
    """Is (g, c) feasible for the STC form (with the aux variable chosen optimally)?"""
    b = NlpBuilder()
    g, c = ca.SX.sym("g"), ca.SX.sym("c")
    add_stc(b, g, c, form, slack, eps)
    prob = b.build("t")
    if form == "aux":
        sigma = max(-g_val, 0.0)  # the unique solution of (4a)
        w = np.array([sigma])
    else:
        w = np.zeros(0)
    fun = ca.Function("g", [prob.w, g, c], [prob.g])
    vals = np.asarray(fun(w, g_val, c_val)).ravel()
    return bool(np.all(vals >= prob.lbg - 1e-12) and np.all(vals <= prob.ubg + 1e-12))


@pytest.mark.parametrize("form", ["literal", "smooth", "squared", "aux"])
def test_stc_forbids_constraint_violation_only_when_triggered(form):
    assert feasible(form, -0.5, 0.0)        # triggered, constraint holds
    assert not feasible(form, -0.5, 0.3)    # triggered, constraint violated
    assert feasible(form, 0.5, 0.3)         # not triggered: anything goes
    assert feasible(form, 0.0, 0.3)         # trigger is strict


def test_smooth_max_has_the_sign_of_its_argument():
    z = np.array([-1.0, -1e-3, 0.0, 1e-3, 1.0])
    m = np.array([float(smooth_max0(v, 1e-2)) for v in z])
    assert np.all(np.sign(m) == np.sign(z))
    assert abs(float(smooth_max0(1.0, 1e-6)) - 1.0) < 1e-6


def test_complementarity_relaxation():
    b = NlpBuilder()
    a, c, s = ca.SX.sym("a"), ca.SX.sym("c"), ca.SX.sym("s")
    add_complementarity(b, a, c, s)
    prob = b.build("t")
    fun = ca.Function("g", [a, c, s], [prob.g])

    def ok(av, cv, sv):
        v = np.asarray(fun(av, cv, sv)).ravel()
        return bool(np.all(v >= prob.lbg) and np.all(v <= prob.ubg))
    assert ok(0.0, 2.0, 0.0) and ok(2.0, 0.0, 0.0)
    assert not ok(1.0, 1.0, 0.0) and ok(1.0, 1.0, 1.0)
    assert not ok(-1.0, 0.0, 0.0)


def test_stc_solve_picks_constraint_when_triggered():
    # min (c - 1)^2 s.t. g < 0 => c <= 0, with g fixed negative: the optimum is c = 0
    for g_val, expected in ((-1.0, 0.0), (1.0, 1.0)):
        b = NlpBuilder()
        c = b.var("c", 1, lb=-5, ub=5, init=0.5)
        add_stc(b, ca.SX(g_val), c, "smooth", 0)
        b.cost += (c - 1) ** 2
        prob = b.build("t")
        solver = ca.nlpsol("s", "ipopt", {"x": prob.w, "f": prob.f, "g": prob.g},
                           {"ipopt.print_level": 0, "print_time": False})
        sol = solver(x0=prob.w0, lbx=prob.lbw, ubx=prob.ubw, lbg=prob.lbg, ubg=prob.ubg)
        assert abs(float(sol["x"][0]) - expected) < 1e-4
