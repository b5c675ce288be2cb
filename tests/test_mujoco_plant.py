"""The MuJoCo pusher-slider plant: state read-back, a straight push, the measured limit
surface, and a closed-loop episode on it."""
import math

import numpy as np
import pytest

from conftest import DATA
from formulations.pusher_slider.model import SliderParams
from formulations.pusher_slider.model import STICK
from plants.mujoco_pusher import MujocoPlantParams, MujocoPushingPlant, measure_limit_surface
from pipeline.config import load_experiment
from pipeline.sampling import trial_rng
from pipeline.tasks import qs_mpc

P, M = SliderParams(), MujocoPlantParams()


def test_reset_places_box_and_pusher_as_the_state_says():
    x0 = np.array([0.1, -0.05, 0.7, 0.02])
    np.testing.assert_allclose(MujocoPushingPlant(P, M, x0).state, x0, atol=1e-9)


def test_heading_stays_continuous_past_pi():
    # regression: theta was wrapped to (-pi, pi], so an eight's heading jumped by 2 pi and the
    # controller chased a 2 pi orientation error
    plant = MujocoPushingPlant(P, M, np.array([0.0, 0.0, 3.0, 0.0]))
    quat = plant.model.joint("slider").qposadr[0] + 3
    theta = [plant.state[2]]
    for turn in np.linspace(3.0, 9.0, 25)[1:]:  # turn the box on by 0.25 rad at a time
        plant.data.qpos[quat:quat + 4] = [math.cos(turn / 2), 0, 0, math.sin(turn / 2)]
        theta.append(plant.state[2])
    np.testing.assert_allclose(theta, np.linspace(3.0, 9.0, 25), atol=1e-9)


def test_central_push_moves_the_box_straight_at_the_pusher_speed_and_sticks():
    plant = MujocoPushingPlant(P, M, np.zeros(4))
    plant.command(np.array([0.05, 0.0]))  # held over the three steps
    plant.advance(0.3)  # close the contact
    plant.advance(0.3)
    x1 = plant.measurement().state
    plant.advance(0.3)
    x2, mode = plant.measurement().state, plant.measurement().mode
    # a velocity servo lags by the load over its gain: the support's friction f_max
    assert (x2[0] - x1[0]) / 0.3 == pytest.approx(0.05 - P.f_max / M.pusher_gain, rel=0.01)
    assert abs(x2[1]) < 1e-4 and abs(x2[2]) < 1e-3 and mode == STICK


def test_measured_support_friction():
    # on a 2 x 2 grid the box rests on four points: c is their distance from the centre
    corners = measure_limit_surface(P, M.model_copy(update={"support_grid": 2}))
    assert corners["f_max"] == pytest.approx(P.f_max, rel=0.03)
    assert corners["c"] == pytest.approx(math.sqrt(2) * (P.side / 2 - M.support_radius_m), rel=0.02)
    # the 5 x 5 grid: friction force as Coulomb says; c measured, larger than uniform pressure's
    grid = measure_limit_surface(P, M)
    assert grid["f_max"] == pytest.approx(P.f_max, rel=0.1)
    assert P.c < grid["c"] < corners["c"]


def test_mpc_episode_on_mujoco_tracks_the_line():
    exp = load_experiment(DATA / "mpc_small.yaml")
    cond = next(c for c in exp.conditions if c.name == "nlp_stc")
    plant = {"kind": "mujoco"}
    task = type(cond.task).model_validate({**cond.task.model_dump(), "plant": plant})
    out = qs_mpc.run(cond.model_copy(update={"task": task}),
                     qs_mpc.sample(task, trial_rng(exp.seed, 0)), 120.0)
    m = out.metrics
    assert m["success"], m["failure_reason"]
    assert m["tracking_error_mean_m"] < 0.03 and m["solve_fail_count"] == 0
    assert m["plant_limit_surface_c_m"] > P.c
