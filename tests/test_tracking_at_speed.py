"""The tracking variant: the deviation input cost on a reference whose poses and nominal inputs
are one trajectory (heading sticking), the checks that keep the two consistent."""
import numpy as np
import pytest

from conftest import DATA, ROOT
from formulations.friction import STCFriction
from formulations.pusher_slider.model import SliderParams
from formulations.pusher_slider.nlp import build_pushing_nlp, inputs_of
from formulations.pusher_slider.scene import PushingLimits, TrackingWeights
from pipeline.config import ConfigError, load_experiment
from pipeline.tasks.pushing.targets import CircleReference, check_sticking, reference
from solvers.registry import get_solver
from solvers.config import SolverConfig

P, LIM = SliderParams(), PushingLimits(fn_max=2.0)
W = TrackingWeights(q=(30, 30, 1, 0), q_n=(6000, 6000, 200, 0), r=(0.5, 0.5, 0.005))
STC = STCFriction(kind="stc", form="smooth", eps=1e-2, slack_weight=1e3)
FAST_CIRCLE = CircleReference(kind="circle", radius_m=0.15, laps=1, angular_velocity_radps=1.2,
                              heading="sticking")


def plan_on_reference(u_ref):
    """IPOPT's plan from the reference's first pose along 35 steps of 0.04 s (RK4)."""
    n, h = 35, 0.04
    x_ref, u_nom = reference(FAST_CIRCLE, h * np.arange(n + 1), P)
    prob = build_pushing_nlp(P, LIM, W, STC, h, x_ref[:, 0], x_ref, integrator="rk4",
                             u_ref=u_nom[:, :n] if u_ref else None)
    res = get_solver("ipopt").solve(prob, SolverConfig(name="ipopt", options={"print_level": 0}))
    assert res.success, res.status
    sol = prob.decode(res.solution)
    return sol["x"], inputs_of(sol), x_ref, u_nom[:, :n]


def test_deviation_cost_plans_the_nominal_push_on_a_consistent_reference():
    x, u, x_ref, u_nom = plan_on_reference(u_ref=True)
    assert np.abs(u[:2] - u_nom[:2]).max() < 0.02 * u_nom[0].max()
    assert np.hypot(*(x[:2] - x_ref[:2])).max() < 5e-4


def test_absolute_cost_lags_the_same_reference():
    """The paper's u'Ru trades force for tracking error: the plan pushes less and falls behind
    (the variant exists because of this)."""
    x, u, x_ref, u_nom = plan_on_reference(u_ref=False)
    assert u[0].mean() < 0.9 * u_nom[0].mean()
    assert np.hypot(*(x[:2, -1] - x_ref[:2, -1])) > 5e-3


def test_sticking_reference_outside_the_friction_cone_is_refused():
    tight = FAST_CIRCLE.model_copy(update={"radius_m": 0.02, "angular_velocity_radps": 3.0})
    with pytest.raises(ValueError, match="task.reference.heading: sticking needs"):
        check_sticking(tight, P)
    check_sticking(FAST_CIRCLE, P)  # the 0.15 m circle is inside it


def test_deviation_cost_needs_the_reference_inputs(tmp_path):
    text = (ROOT / "experiments" / "eight_at_speed.yaml").read_text()
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("extends: fig3_eight.yaml",
                                f"extends: {ROOT / 'experiments' / 'fig3_eight.yaml'}")
                   .replace("initial_control: feasible", "initial_control: trivial"))
    with pytest.raises(ConfigError, match="input_cost: deviation .* initial_control: feasible"):
        load_experiment(bad)
    planning = (DATA / "qs_small.yaml").read_text()
    assert "kind: qs_nlp" in planning
    bad.write_text(planning.replace("kind: qs_nlp", "kind: qs_nlp, input_cost: deviation", 1))
    with pytest.raises(ConfigError, match="input_cost: deviation"):
        load_experiment(bad)
