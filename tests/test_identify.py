"""The limit-surface ratio identified from pushing data (hardware.identify): a block moved by
the controllers' own model with a known c gives that c back, from poses sampled as a tracker
gives them; a push that never turns the block identifies nothing."""
import numpy as np
import pytest

from formulations.pusher_slider.model import SliderParams, dynamics
from hardware.identify import fit_c

SIDE, RADIUS, RATE_HZ = 0.1, 0.005, 30.0


def _push(c_m: float, turning: bool, seconds: float = 12.0, dt: float = 1e-3):
    """Block poses (3, n) and pusher centres (2, n) at the tracker's rate, world frame: the
    model's block pushed at (-a/2, py) with the force's tangential part and py varying."""
    p = SliderParams(side=SIDE, mass=1.0, mu_ground=0.4, mu_pusher=0.3, c_m=c_m)
    x, out, every = np.array([0.0, 0.0, 0.0, 0.0]), [], int(round(1.0 / (RATE_HZ * dt)))
    for k in range(int(seconds / dt)):
        t = k * dt
        u = (1.5, 0.3 * np.sin(0.8 * t), 0.02 * np.cos(0.5 * t)) if turning else (1.5, 0.0, 0.0)
        if k % every == 0:
            c, s = np.cos(x[2]), np.sin(x[2])
            bx, by = -0.5 * SIDE - RADIUS, x[3]          # the pusher's centre, block frame
            out.append([t, *x[:3], x[0] + c * bx - s * by, x[1] + s * bx + c * by])
        x = x + dt * np.array(dynamics(x, u, p, np))
    a = np.array(out).T
    return a[0], a[1:4], a[4:6]


def test_the_fit_gives_the_models_c_back():
    for c_m in (0.038, 0.05, 0.075):
        fit = fit_c(*_push(c_m, turning=True), SIDE, RADIUS)
        assert fit.samples > 200
        assert fit.c_m == pytest.approx(c_m, rel=0.02)


def test_the_fit_stands_the_trackers_noise():
    t, block, pusher = _push(0.05, turning=True)
    rng = np.random.default_rng(0)
    block = block + np.r_[np.full(2, 3e-4), 5e-3][:, None] * rng.standard_normal(block.shape)
    pusher = pusher + 3e-4 * rng.standard_normal(pusher.shape)
    assert fit_c(t, block, pusher, SIDE, RADIUS).c_m == pytest.approx(0.05, rel=0.1)


def test_a_push_that_never_turns_the_block_identifies_nothing():
    fit = fit_c(*_push(0.05, turning=False), SIDE, RADIUS)
    assert fit.c_m is None and fit.samples == 0 and fit.touching > 200
