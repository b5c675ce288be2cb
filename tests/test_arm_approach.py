"""How a plan's tip approaches a face: the soft landing (`landing_speed_mps`) meets it at no
more than the declared speed, where without it the tip closes the start's gap in two steps;
without hovering (`hover_gap_m`) the tip is on the face or clear of it at every knot."""
from pathlib import Path

import numpy as np
import pytest

from formulations.arm.cito import build, plan
from pipeline.config import load_experiment
from pipeline.tasks import arm_pushing
from solvers.registry import get_solver

ROOT = Path(__file__).resolve().parents[1]
LANDING = 0.02   # m/s


def _plan_gaps(**options) -> np.ndarray:
    """The rotation task over 8 knots to 0.1 rad with the formulation `options`: the gaps
    (m) at the knots of its plan."""
    cond = load_experiment(ROOT / "experiments" / "table1_gap_rate_friction.yaml").conditions[0]
    task = cond.task.model_copy(update={"horizon": cond.task.horizon.model_copy(update={"n": 8})})
    solver = cond.solver.model_copy(update={"derivatives": "symbolic"})
    form = cond.formulation.model_copy(update=options)
    x0 = arm_pushing.start_state(task)
    problem = build(form, task.scene, task.horizon, task.limits, x0, x0[12:13] + 0.1)
    res = get_solver(solver.name).solve(problem, solver, 120.0)
    assert res.success, res.status
    p = plan(problem, res.solution)
    return arm_pushing.knot_geometry(task.scene, p["q"], p["v"], p["q_box"], p["v_box"])["phi"][0]


def _approach_at_contact(landing: float | None) -> tuple[float, np.ndarray]:
    """The rotation task over 8 knots to 0.1 rad: the tip's approach speed (m/s) over the step
    that closes the gap (the first knot within 0.1 mm of the face), beyond the gap left at its
    end (phi_k - 2 phi_{k+1}) / h, and the gaps (m)."""
    phi = _plan_gaps(landing_speed_mps=landing)
    k = int(np.argmax(phi < 1e-4))
    return (phi[k - 1] - 2 * phi[k]) / 0.05, phi


@pytest.mark.parametrize("landing", [None, LANDING])
def test_the_tip_meets_the_face_at_the_landing_speed(landing):
    speed, phi = _approach_at_contact(landing)
    if landing is None:
        assert speed > 3 * LANDING                 # the start's 1 cm closed in two steps
    else:
        assert speed <= LANDING + 1e-6
        h = 0.05
        assert np.all(phi[:-1] - phi[1:] <= h * LANDING + phi[1:] + 1e-7)


@pytest.mark.parametrize("hover_gap", [None, 0.003])
def test_without_hovering_the_tip_is_on_the_face_or_clear_of_it(hover_gap):
    """After its first contact the plan's tip stays within 0.02 mm of the face, where the
    rule has it back off to 3 mm between pushes and return."""
    phi = _plan_gaps(hover_gap_m=hover_gap)
    after = phi[int(np.argmax(phi < 2e-5)):]
    if hover_gap is None:
        assert after.max() < 2e-5
    else:
        assert after.max() >= hover_gap - 1e-6
        assert np.all((after < 2e-5) | (after >= hover_gap - 1e-6))
