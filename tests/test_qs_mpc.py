"""Closed-loop episodes: references, the controllers in the loop, episode metrics."""
import math

import numpy as np
import pytest

from conftest import DATA, ROOT
from formulations.pusher_slider.model import SliderParams, dynamics
from pipeline.tasks.pushing.targets import central_push, eight_pose, reference
from pipeline.config import load_experiment
from pipeline.recording import read_series, read_strips
from pipeline.runner import run_experiment
from pipeline.store import load_table
from pipeline.sampling import trial_rng
from pipeline.tasks import qs_mpc
from pipeline.tasks.pushing.tracking import control_step_times, predicted_positions, track_errors
from pipeline.tasks.qs_mpc import controller

P = SliderParams()


def test_central_push_turns_the_body_and_slides_it_sideways():
    offset, u = central_push(np.array([0.05]), np.array([0.3]), P)
    dx = dynamics(np.zeros(4), u[:, 0], P, np)
    assert offset[0] == 0.0 and dx[0] == pytest.approx(0.05) and dx[2] == pytest.approx(0.3)
    assert abs(u[1, 0]) <= P.mu_pusher * u[0, 0]  # inside the friction cone
    # the moment's tangential force also moves the body sideways (tangent heading's sideslip)
    assert dx[1] == pytest.approx(P.a_ls[1] * u[1, 0]) and dx[1] < -1e-3


def test_sticking_heading_makes_poses_and_inputs_one_trajectory():
    """Regression: the nominal inputs claimed the twist (v, 0, omega) and slid the body
    sideways; with heading sticking the model driven by them follows the reference's poses."""
    from pipeline.config import load_experiment as load
    ref = load(ROOT / "experiments" / "eight_at_speed.yaml").conditions[0].task.reference
    ref = ref.model_copy(update={"heading": "sticking", "laps": 1})
    t = np.linspace(0.0, 4 * math.pi / ref.angular_velocity_radps, 4001)
    poses, u = reference(ref, t, P)
    x = poses[:, 0].copy()
    for k in range(t.size - 1):  # RK4 with the input held
        def f(z):
            return np.array(dynamics(z, u[:, k], P, np))
        h = t[k + 1] - t[k]
        k1 = f(x); k2 = f(x + h / 2 * k1); k3 = f(x + h / 2 * k2); k4 = f(x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        if k + 1 == t.size // 2 - 1:  # the first circle, before the turn reverses
            assert np.hypot(*(x[:2] - poses[:2, k + 1])) < 1e-4
            assert abs(x[2] - poses[2, k + 1]) < 1e-4
    tangent = reference(ref.model_copy(update={"heading": "tangent"}), t, P)
    assert np.abs(tangent[0][2] - poses[2]).max() > 0.1  # the sideslip angle is no rounding


def test_eight_is_continuous_and_closes_after_a_lap():
    w, r = 0.3, 0.15
    t = np.linspace(0, 4 * math.pi / w, 2001)
    pose = eight_pose(t, r, w)
    assert np.max(np.hypot(*np.diff(pose[:2], axis=1))) < 2 * r * w * (t[1] - t[0])
    # the heading is continuous too (regression: it jumped by 2 pi between the circles)
    assert np.max(np.abs(np.diff(pose[2]))) < 2 * w * (t[1] - t[0])
    # and follows the path's direction of travel
    d = np.diff(pose[:2], axis=1)
    travel = np.arctan2(d[1], d[0])
    mid = 0.5 * (pose[2, 1:] + pose[2, :-1])
    assert np.max(np.abs(np.angle(np.exp(1j * (travel - mid))))) < 1e-2
    np.testing.assert_allclose(pose[:2, -1], [0.0, 0.0], atol=1e-9)
    assert pose[1].max() == pytest.approx(2 * r) and pose[1].min() == pytest.approx(-2 * r)


@pytest.fixture(scope="module")
def episodes(tmp_path_factory):
    out = tmp_path_factory.mktemp("mpc")
    exp = load_experiment(DATA / "mpc_small.yaml")
    run_experiment(exp, out, quiet=True)
    table = load_table(out).set_index("condition")
    table.attrs["out"] = out
    return table


@pytest.mark.parametrize("controller", ["nlp_stc", "nlp_stc_rti", "nlp_stc_rti_init", "miqp"])
def test_controllers_track_the_line_in_closed_loop(episodes, controller):
    row = episodes.loc[controller]
    assert row.success, row.failure_reason
    assert row.control_steps == 7 and row.solve_fail_count == 0
    assert row.tracking_error_mean_m < 0.03 and row.final_error_m < 0.03
    assert row.mode_agreement >= 0.7
    assert row.solve_time_median_s <= row.solve_time_max_s


def test_episode_records_the_predicted_horizon_and_solver_figures(episodes):
    row = episodes.loc["nlp_stc"]
    out = episodes.attrs["out"]
    traj = np.load(out / row.trajectory_file)
    horizon = traj["x_horizon"]
    assert horizon.shape == (row.control_steps, 4, 11)
    # each prediction starts at the state measured at its step
    np.testing.assert_allclose(horizon[:, :, 0], traj["x_rollout"][:, :-1].T, atol=1e-6)
    np.testing.assert_allclose(read_strips(out / row.recording, "/world/horizon"),
                               horizon[:, :2].transpose(0, 2, 1), atol=1e-6)
    series = read_series(out / row.recording)
    np.testing.assert_allclose(series["/series/command"][1].T, traj["pusher_velocity_world"])
    np.testing.assert_allclose(series["/series/solve_time"][1][:, 0], 1e3 * traj["solve_time_s"])
    np.testing.assert_array_equal(series["/series/iterations"][1][:, 0], traj["iterations"])
    np.testing.assert_allclose(series["/series/violation"][1][:, 0], traj["constraint_violation"])


def test_predicted_positions_interpolate_between_knots():
    horizons = np.zeros((2, 4, 4))
    horizons[:, 0, :] = [0.0, 0.3, 0.6, 0.9]  # x = t along the knots, h = 0.3 s
    horizons[1, 1, :] = 1.0
    ahead = predicted_positions(horizons, 0.3, 0.1)
    np.testing.assert_allclose(ahead, [[0.1, 0.1], [0.0, 1.0]])
    np.testing.assert_allclose(predicted_positions(horizons, 0.3, 0.3)[0], [0.3, 0.3])


def test_episode_compares_the_plan_with_plant_and_reference(episodes):
    row = episodes.loc["nlp_stc"]
    traj = np.load(episodes.attrs["out"] / row.trajectory_file)
    # on the exact plant the NLP's one-step prediction (sticking pushes) is nearly exact,
    # while what it aims for is off the reference by its own trade-off
    one_step = np.hypot(*(traj["x_horizon"][:, :2, 1].T - traj["x_rollout"][:2, 1:]))
    assert row.prediction_error_mean_m == pytest.approx(one_step.mean())
    assert row.prediction_error_mean_m < 2e-3 < row.plan_error_mean_m


def test_controller_solves_from_a_measured_state_past_the_face_bound():
    # a measured py beyond py_max (MuJoCo's round pusher at the face end) made the NLP's
    # fixed initial state infeasible, and every solve of the episode failed
    exp = load_experiment(DATA / "mpc_small.yaml")
    cond = next(c for c in exp.conditions if c.name == "nlp_stc")
    task = cond.task
    n, h = task.horizon.n, task.horizon.h
    params = SliderParams()
    x_ref, u_ref = reference(task.reference, h * np.arange(n + 1), params)
    ctrl = controller(cond, lambda t: u_ref[:, :n])
    x = x_ref[:, 0] + np.array([0.0, 0.0, 0.0, task.limits.py_max + 0.004])
    u0, res, predicted, _ = ctrl.solve(x, x_ref, 0.0, 0.0, 60.0)
    assert res.success and u0 is not None
    assert predicted[3, 0] == pytest.approx(task.limits.py_max)


def test_initial_solve_is_timed_apart_from_the_control_steps(episodes):
    out = episodes.attrs["out"]
    init = episodes.loc["nlp_stc_rti_init"]
    traj = np.load(out / init.trajectory_file)
    np.testing.assert_array_equal(traj["initial_solve"], [True] + [False] * 6)
    assert traj["iterations"][0] > 2 and set(traj["iterations"][1:]) == {2}  # IPOPT, then RTI
    steps = control_step_times(traj)
    assert init.solve_time_median_s == pytest.approx(np.median(steps))
    assert init.solve_time_max_s == pytest.approx(steps.max())
    assert init.init_solve_time_s == pytest.approx(traj["solve_time_s"][0])
    plain = episodes.loc["nlp_stc_rti"]
    assert plain.init_solve_time_s == 0.0
    assert not np.load(out / plain.trajectory_file)["initial_solve"].any()


def test_rti_first_plan_is_the_ipopt_controllers_plan():
    # from fig3_line's first perturbed start the Gauss-Newton SQP settles on a worse KKT point
    # than IPOPT's (objective 2.06 against 1.91), and the real-time iterations tracked that
    # plan's transient (9.0 against 8.6 mm mean error over 20 episodes); the initial solver
    # gives them IPOPT's plan
    exp = load_experiment(ROOT / "experiments" / "fig3_line.yaml")
    cond = {c.name: c for c in exp.conditions}
    task = cond["nlp_stc"].task
    n, h = task.horizon.n, task.horizon.h
    sample = qs_mpc.sample(task, trial_rng(exp.seed, 0))
    x_ref, u_ref = reference(task.reference, h * np.arange(n + 1), P)
    x = x_ref[:, 0] + np.array([sample[f"start_d{k}"] for k in ("x", "y", "theta", "py")])
    first = {}
    for name in ("nlp_stc", "nlp_stc_rti"):
        step = controller(cond[name], lambda t: u_ref[:, :n]).solve(x, x_ref, 0.0, 0.0, 60.0)
        assert step.result.success
        first[name] = step
    assert first["nlp_stc_rti"].initial and not first["nlp_stc"].initial
    assert first["nlp_stc_rti"].result.objective == pytest.approx(
        first["nlp_stc"].result.objective, rel=1e-9)


@pytest.mark.parametrize("direction", [1.0, -1.0])
def test_track_errors_are_signed_toward_the_turns_inside_and_ahead(direction):
    # a circle of radius 0.15 m about the origin, counter-clockwise (+1) or clockwise (-1),
    # heading along the travel; inside the circle is positive across, ahead positive along
    r, phi = 0.15, 0.3 * np.linspace(0.0, 2.0, 41)
    ref = np.vstack([r * np.cos(phi), direction * r * np.sin(phi), direction * (phi + np.pi / 2)])
    cross, along = track_errors(0.14 * ref[:2] / r, ref)
    np.testing.assert_allclose(cross, 0.01, atol=1e-12)
    np.testing.assert_allclose(along, 0.0, atol=1e-12)
    d = 0.1  # rad ahead on the circle: along r sin d, and the chord cuts inside by r (1 - cos d)
    cross, along = track_errors(np.vstack([r * np.cos(phi + d), direction * r * np.sin(phi + d)]), ref)
    np.testing.assert_allclose(along, r * np.sin(d), atol=1e-12)
    np.testing.assert_allclose(cross, r * (1 - np.cos(d)), atol=1e-12)


def test_every_declared_metric_is_in_the_rows(episodes):
    # report.metrics may name only what a task kind declares: each declared name must be a column
    from pipeline.tasks.qs_mpc import METRICS
    assert set(METRICS) <= set(episodes.columns)


def test_step_iterations_split_the_steps_at_the_horizon_reaching_the_references_end():
    """Steps whose horizon (its last knot) ends after the reference's end count as past it;
    the cold first solve counts in neither."""
    from pipeline.tasks.qs_mpc import step_iterations
    iters = np.array([90, 4, 4, 5, 12, 14])
    initial = np.array([True, False, False, False, False, False])
    horizon_end = 10.0 + np.arange(6)      # the reference ends at 12 s
    m = step_iterations(iters, initial, horizon_end, 12.0)
    assert m == {"step_iterations_median": 5.0, "step_iterations_median_before_end": 4.0,
                 "step_iterations_median_past_end": 12.0}
    assert np.isnan(step_iterations(iters, initial, horizon_end, 100.0)[
        "step_iterations_median_past_end"])


def test_step_functions_are_the_warm_steps_median_and_nan_for_solvers_that_do_not_say():
    from pipeline.tasks.qs_mpc import step_functions
    initial = np.array([True, False, False, False])
    m = step_functions(np.array([5.0, 0.01, 0.03, 0.02]), np.array([90, 4, 8, 6]), initial)
    assert m == {"function_time_median_s": 0.02, "function_calls_median": 6.0}
    silent = step_functions(np.full(4, np.nan), np.full(4, np.nan), initial)
    assert all(np.isnan(v) for v in silent.values())
