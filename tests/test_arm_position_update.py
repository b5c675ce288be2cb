"""The box's position update (formulation.position_update) on a released slide: the box starts at
1 m/s away from a still arm and slides to rest on the table under Coulomb's support friction,
simulated by the planner's own model at its own step (plants.arm_planner_model). Backward
Euler stops h v0 / 2 short of Coulomb's distance v0^2 / (2 mu g), the trapezoidal rule at it
(MuJoCo's released box slides Coulomb's distance: tests/test_arm_execution.py)."""
from pathlib import Path

import numpy as np
import pytest

from pipeline.config import load_experiment
from pipeline.tasks import arm_pushing
from plants.arm_planner_model import PlannerModelSim

ROOT = Path(__file__).resolve().parents[1]


def slide(update: str) -> tuple[float, float, float]:
    """(the model's slide, Coulomb's, h v0 / 2), m."""
    exp = load_experiment(ROOT / "experiments" / "table1_gap_rate_activation.yaml")
    cond = next(c for c in exp.conditions if c.name == "ipopt_without_ca_gap_rate")
    task = cond.task
    causes = load_experiment(ROOT / "experiments" / "table1_execution_activation.yaml"
                             ).conditions[0].task.replay.causes
    form = cond.formulation.model_copy(update={"position_update": update})
    n, h, v0 = 14, task.horizon.h, 1.0
    sim = PlannerModelSim(form, task.scene, task.horizon.model_copy(update={"n": n}),
                          task.limits, 1, causes.solver, 1e-6)
    x0 = arm_pushing.start_state(task)
    x0[14] = v0                                             # the box's x velocity
    still = (np.repeat(x0[:6, None], n + 1, 1), np.zeros((6, n + 1)))
    states, solved, status = sim.simulate(x0, x0[12:14], np.zeros((6, n)), still)
    assert solved == n, status
    assert abs(states[14, -1]) < 1e-2                       # at rest (the smoothing's creep)
    box = task.scene.box
    return (states[12, -1] - x0[12], v0 ** 2 / (2 * box.mu_ground * task.scene.gravity_mps2),
            h * v0 / 2)


@pytest.mark.parametrize("update, short_by", [("backward_euler", 1.0), ("trapezoidal", 0.0)])
def test_the_box_slides_short_by_half_a_step_under_backward_euler_only(update, short_by):
    model, coulomb, half_step = slide(update)
    assert model == pytest.approx(coulomb - short_by * half_step, abs=5e-3)
