"""Friction on solved trajectories: dissipation, the friction law and agreement with the plant.

The reference asks the pusher to move along the face (a weight on py), so the plan must slide;
whatever sign convention the formulation used, the friction force the pusher feels (-ft) must
do non-positive work on its slip dpy, and the independent exact plant must take the same
sliding mode when the plan is executed.
"""
import numpy as np
import pytest

from formulations.friction import CCFriction, STCFriction
from formulations.pusher_slider.model import SliderParams
from formulations.pusher_slider.nlp import build_pushing_nlp, inputs_of
from formulations.pusher_slider.scene import PushingLimits, TrackingWeights
from formulations.pusher_slider.model import STICK
from plants.exact_plant import ExactPlant
from pipeline.tasks.qs_planning import friction_violation, plan_modes, rollout
from solvers.registry import get_solver
from solvers.config import SolverConfig

P, LIM = SliderParams(), PushingLimits()
W = TrackingWeights(q=(30, 30, 1, 300), q_n=(6000, 6000, 200, 3000), r=(0.5, 0.5, 0.005))
FORMS = {"stc_smooth": STCFriction(kind="stc", form="smooth", eps=1e-2, slack_weight=1e3),
         "stc_aux": STCFriction(kind="stc", form="aux", eps=1e-2, slack_weight=1e3),
         "cc": CCFriction(kind="cc", slack_weight=1e3)}


def solve(model, py_goal):
    n, h = 35, 0.1
    x0 = np.zeros(4)
    goal = np.array([0.1, 0.0, 0.0, py_goal])
    ref = np.linspace(x0, goal, n + 1).T
    prob = build_pushing_nlp(P, LIM, W, model, h, x0, ref)
    res = get_solver("ipopt").solve(prob, SolverConfig(name="ipopt", options={"print_level": 0}))
    sol = prob.decode(res.solution)
    return res, sol["x"], inputs_of(sol)


@pytest.mark.parametrize("form", sorted(FORMS))
@pytest.mark.parametrize("py_goal", [0.03, -0.03])
def test_sliding_plan_dissipates_and_matches_plant(form, py_goal):
    res, x, u = solve(FORMS[form], py_goal)
    assert res.success, res.status
    fn, ft, dpy = u
    sliding = np.abs(dpy) > 1e-3
    assert sliding.sum() >= 3, "the reference must force the pusher to slide"
    assert np.all(ft * dpy >= -1e-6), "friction on the pusher must not do positive work"
    assert np.all(np.sign(ft[sliding & (fn > 1e-3)]) == np.sign(dpy[sliding & (fn > 1e-3)]))
    assert friction_violation(u, P.mu_pusher, 1e-3).max() < 1e-3
    _, _, plant_modes = rollout(ExactPlant(P), x, 0.1, 1e-3)
    planned = plan_modes(u, 1e-3)
    both = (planned != STICK) & (fn > 1e-2)
    assert np.mean(plant_modes[both] == planned[both]) >= 0.8


def test_sticking_on_the_cone_edge_is_not_counted_as_sliding():
    # A plan that sticks with ft = -mu fn exactly: executed, the plant may slip by micrometres
    # (its motion is exact, the plan's Euler step is not); below the slip threshold that is
    # sticking, as the plan's own modes are read. Regression: modes were read from the cone
    # alone and such plans showed mode agreement of 0.2.
    n, h = 35, 0.1
    u = np.tile([[0.3], [-P.mu_pusher * 0.3], [0.0]], (1, n))
    x = np.zeros((4, n + 1))
    x[3, 0] = 0.01
    from formulations.pusher_slider.model import dynamics
    for k in range(n):
        x[:, k + 1] = x[:, k] + h * np.array(dynamics(x[:, k], u[:, k], P, np))
    x_roll, _, modes = rollout(ExactPlant(P), x, h, 1e-3)
    # the Euler plan drifts from the exact motion, so the last steps may slip for real
    assert np.mean(modes == STICK) >= 0.9, modes
    assert np.all(modes[:30] == STICK), modes
