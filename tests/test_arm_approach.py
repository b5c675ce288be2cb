"""How a plan's tip approaches a face: the soft landing (`landing_speed_mps`) meets it at no
more than the declared speed, where without it the tip closes the start's gap in two steps;
without hovering (`hover_gap_m`) the tip is on the face or clear of it at every knot; without
sliding contact (`no_slip_gap_m`) a tip near the face moves with it."""
from pathlib import Path

import numpy as np
import pytest

from formulations.arm.cito import build, plan
from pipeline.config import load_experiment
from pipeline.tasks import arm_pushing
from solvers.registry import get_solver

ROOT = Path(__file__).resolve().parents[1]
LANDING = 0.02   # m/s


def _plan_geometry(angle: float = 0.1, **options) -> dict[str, np.ndarray]:
    """The rotation task over 8 knots to `angle` (rad) with the formulation `options`: its
    plan's knot geometry (arm_pushing.knot_geometry)."""
    cond = load_experiment(ROOT / "experiments" / "table1_gap_rate_friction.yaml").conditions[0]
    task = cond.task.model_copy(update={"horizon": cond.task.horizon.model_copy(update={"n": 8})})
    solver = cond.solver.model_copy(update={"derivatives": "symbolic"})
    form = cond.formulation.model_copy(update=options)
    x0 = arm_pushing.start_state(task)
    problem = build(form, task.scene, task.horizon, task.limits, x0, x0[12:13] + angle)
    res = get_solver(solver.name).solve(problem, solver, 120.0)
    assert res.success, res.status
    p = plan(problem, res.solution)
    return arm_pushing.knot_geometry(task.scene, p["q"], p["v"], p["q_box"], p["v_box"])


def _plan_gaps(**options) -> np.ndarray:
    """The gaps (m) at the knots of the plan of `_plan_geometry`."""
    return _plan_geometry(**options)["phi"][0]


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


@pytest.mark.parametrize("no_slip_gap", [None, 0.003])
def test_without_sliding_contact_a_tip_near_the_face_moves_with_it(no_slip_gap):
    """To 0.5 rad the plan's tip slides along the face at more than 2 cm/s at some knot
    within 0.5 mm of it, where the rule keeps it within the 1.1 cm/s that the slack's
    tolerance (1e-4 (m/s)^2) leaves there."""
    g = _plan_geometry(0.5, no_slip_gap_m=no_slip_gap)
    near = g["phi"][0, 1:] < 5e-4
    slide = np.linalg.norm(g["slip"][0, :, 1:], axis=0)[near]         # m/s
    assert near.any()
    if no_slip_gap is None:
        assert slide.max() > 0.02
    else:
        assert slide.max() <= 0.011
