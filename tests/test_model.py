"""Pusher-slider dynamics: a hand-computed case and finite differences."""
import math

import casadi as ca
import numpy as np

from formulations.pusher_slider.model import (SliderParams, dynamics, pusher_velocity_world,
                                              square_pressure_radius)
from formulations.pusher_slider.nlp import discrete_step

P = SliderParams()


def test_pressure_radius_matches_numerical_integral():
    n = 400
    s = (np.arange(n) + 0.5) / n - 0.5
    xx, yy = np.meshgrid(s, s)
    assert abs(square_pressure_radius(1.0) - np.hypot(xx, yy).mean()) < 1e-5


def test_limit_surface_figures_by_hand():
    f_max = 0.35 * 1.05 * 9.81
    assert math.isclose(P.f_max, f_max)
    c = 0.09 * (math.sqrt(2) + math.log(1 + math.sqrt(2))) / 6
    assert math.isclose(P.c, c)
    assert math.isclose(P.a_ls[2], 2 / (c * f_max) ** 2)


def test_dynamics_hand_computed_central_push():
    # fn = 1 N at py = 0, ft = 0, theta = pi/2: pure translation along world +y at 2/f_max^2
    x = np.array([0.0, 0.0, math.pi / 2, 0.0])
    dx = np.array(dynamics(x, [1.0, 0.0, 0.0], P, np), dtype=float)
    v = 2 / P.f_max**2
    np.testing.assert_allclose(dx, [0.0, v, 0.0, 0.0], atol=1e-12)


def test_dynamics_hand_computed_offset_push_rotates_clockwise():
    # a push above the centre (py > 0) gives moment -py fn < 0: clockwise rotation
    x = np.array([0.0, 0.0, 0.0, 0.02])
    dx = dynamics(x, [1.0, 0.0, 0.01], P, np)
    assert math.isclose(dx[2], P.a_ls[2] * (-0.02))
    assert dx[3] == 0.01


def test_dynamics_jacobian_matches_finite_differences():
    xs, us = ca.SX.sym("x", 4), ca.SX.sym("u", 3)
    f = ca.vertcat(*dynamics(xs, us, P, ca))
    jac = ca.Function("j", [xs, us], [ca.jacobian(f, ca.vertcat(xs, us))])
    fun = ca.Function("f", [xs, us], [f])
    x0, u0 = np.array([0.1, -0.2, 0.7, 0.013]), np.array([0.6, -0.1, 0.02])
    z0 = np.concatenate([x0, u0])
    num = np.zeros((4, 7))
    for i in range(7):
        e = np.zeros(7)
        e[i] = 1e-6
        zp, zm = z0 + e, z0 - e
        num[:, i] = (np.asarray(fun(zp[:4], zp[4:])) - np.asarray(fun(zm[:4], zm[4:]))).ravel() / 2e-6
    np.testing.assert_allclose(np.asarray(jac(x0, u0)), num, atol=1e-6)


def test_pusher_velocity_sticking_equals_contact_point_velocity():
    # with dpy = 0 the pusher moves with the slider's material point under it
    x = np.array([0.0, 0.0, 0.3, 0.01])
    u = [0.5, 0.05, 0.0]
    vx, vy = pusher_velocity_world(x, u, P, np)
    h = 1e-7
    from formulations.pusher_slider.model import pusher_position_world
    x2 = x + h * np.array(dynamics(x, u, P, np))
    p1, p2 = np.array(pusher_position_world(x, P, np)), np.array(pusher_position_world(x2, P, np))
    np.testing.assert_allclose((p2 - p1) / h, [vx, vy], rtol=1e-5, atol=1e-9)


def test_rk4_step_follows_the_model_where_euler_drifts_on_a_turn():
    p = SliderParams()
    x0, u = np.array([0.0, 0.0, 0.3, 0.01]), np.array([0.3, 0.06, 0.0])  # a sticking turn
    xs, us = ca.SX.sym("x", 4), ca.SX.sym("u", 3)
    step = {k: ca.Function(k, [xs, us], [discrete_step(xs, us, p, 0.3, k)]) for k in ("euler", "rk4")}
    fine = x0.copy()
    for _ in range(3000):  # the model's ODE, integrated finely with the input held for 0.3 s
        fine = fine + 1e-4 * np.array(dynamics(fine, u, p, np))
    err = {k: np.linalg.norm(np.asarray(f(x0, u)).ravel()[:2] - fine[:2]) for k, f in step.items()}
    assert err["rk4"] < 1e-5 < 1e-4 < err["euler"]
