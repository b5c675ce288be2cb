"""A recording read back equals the trial's stored trajectory; its blueprint fits the trial."""
import numpy as np

from conftest import DATA
from pipeline.config import load_experiment
from formulations.pusher_slider.model import MODE_NAMES
from pipeline.recording import (read_application_id, read_series, read_states, read_strips,
                                read_verdict)
from pipeline.tasks.pushing.recording import blueprint, bounds, footprint
from pipeline.runner import run_experiment
from pipeline.store import load_table


def test_recording_matches_stored_trajectory(tmp_path):
    exp = load_experiment(DATA / "qs_small.yaml")
    run_experiment(exp, tmp_path, only="stc_*", trial=0, quiet=True)
    row = load_table(tmp_path).iloc[0]
    traj = np.load(tmp_path / row.trajectory_file)
    series = read_series(tmp_path / row.recording)
    for name, source in (("x_plan", "plan"), ("x_rollout", "plant"), ("x_ref", "reference")):
        t, position = series[f"/series/position/{source}"]
        np.testing.assert_allclose(t, traj["time_s"], atol=1e-9)
        np.testing.assert_allclose(position.T, traj[name][:2], rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(series[f"/series/heading/{source}"][1][:, 0], traj[name][2],
                                   rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(series["/series/contact_point/plant"][1][:, 0],
                               traj["x_rollout"][3])
    np.testing.assert_allclose(series["/series/force"][1].T, traj["u_plan"][:2])
    np.testing.assert_allclose(series["/series/slip"][1][:, 0], traj["u_plan"][2])
    for source in ("plan", "plant"):
        t, names = read_states(tmp_path / row.recording, f"/modes/{source}")
        np.testing.assert_allclose(t, traj["time_s"][:-1], atol=1e-9)
        assert names == [MODE_NAMES[m] for m in traj[f"mode_{source}"]]
    x = traj["x_rollout"]
    outlines = [footprint(x[:, k], float(traj["slider_side_m"])) for k in range(x.shape[1])]
    np.testing.assert_allclose(read_strips(tmp_path / row.recording, "/world/slider"), outlines,
                               atol=1e-6)  # float32 in the file
    # the verdict and the kind's own application id (acceptance: the read-back)
    verdict = read_verdict(tmp_path / row.recording)
    assert verdict.startswith("## SUCCESS" if row.success else "## FAILED")
    assert "final_position_error_m" in verdict and row.status in verdict
    assert read_application_id(tmp_path / row.recording) == "stc_cip_qs_planning"
    from pipeline.tasks.qs_planning import METRICS  # what report.metrics may name
    assert set(METRICS) <= set(row.index)
    # the row agrees with the trajectory it came from
    final = traj["x_rollout"][:2, -1]
    goal = np.array([row.goal_x, row.goal_y])
    assert np.hypot(*(final - goal)) == row.final_position_error_m


def view_names(part) -> list[str]:
    """The names of the views in a blueprint container, depth first."""
    if hasattr(part, "class_identifier"):  # a view
        return [str(part.name)]
    return [n for c in part.contents for n in view_names(c)]


def test_blueprint_has_fixed_bounds_and_no_panel_without_data():
    t = np.linspace(0.0, 1.0, 5)
    path = np.vstack([t, 0.5 * t, 0 * t, 0 * t])
    plan = {"time_s": t, "x_ref": path, "x_rollout": path + 0.01, "slider_side_m": np.array(0.1)}
    x_range, y_range = bounds(plan, 0.1)
    assert x_range == [-0.1, 1.11] and y_range == [-0.1, 0.61]
    names = view_names(blueprint(plan).root_container)
    assert "top-down, world frame (m)" in names and "contact mode per knot" in names
    assert not any("command" in n or "solve time" in n for n in names), names
    episode = {**plan, "x_horizon": np.zeros((4, 4, 3))}
    assert "solve time per step (ms)" in view_names(blueprint(episode).root_container)


def test_a_hardware_recording_keeps_the_live_views_steps_and_the_misses(tmp_path):
    """A hand-made trial of four control steps, the third late and its solve failed, the
    phase changing from approach to track: the recording holds the misses, the iterations, the
    commands, the phase changes, the estimate and the verdict's stop."""
    from pipeline.recording import Verdict, chunks, read_application_id, read_verdict
    from pipeline.tasks.hw_recording import record_hardware
    t = np.linspace(0.0, 0.3, 10)
    steps = np.array([0.0, 0.1, 0.2, 0.3])
    traj = {"time_s": t, "x_ref": np.zeros((4, 10)), "block_true": np.zeros((4, 10)),
            "pusher_true": np.zeros((2, 10)), "pushes": np.zeros((0, 5)),
            "step_time_s": steps, "compute_time_s": np.full(4, 0.01),
            "measurement_age_s": np.full(4, 0.02), "block_side_m": np.array(0.1),
            "step_phase": np.array(["approach", "track", "track", "track"]),
            "step_deadline_missed": np.array([0.0, 0.0, 1.0, 0.0]),
            "step_solve_failed": np.array([0.0, 0.0, 1.0, 0.0]),
            "step_iterations": np.array([0.0, 4.0, 31.0, 5.0]),
            "step_estimate": np.zeros((4, 4)), "step_command": np.ones((2, 4)),
            "step_reference": np.c_[np.full((4, 1), np.nan), np.zeros((4, 3))]}
    row = {"success": False, "status": "stopped", "tracking_error_mean_m": 0.01,
           "failure_reason": "stopped: solver: 5 failed solves in a row"}
    path = tmp_path / "trial.rrd"
    record_hardware(path, "test", traj, Verdict.of(row, ("tracking_error_mean_m",), None))
    series = read_series(path)
    np.testing.assert_array_equal(series["/series/misses/deadline"][1][:, 0], [0, 0, 1, 0])
    np.testing.assert_array_equal(series["/series/misses/solve"][1][:, 0], [0, 0, 1, 0])
    np.testing.assert_array_equal(series["/series/iterations"][1][:, 0], [0, 4, 31, 5])
    assert series["/series/command"][1].shape == (4, 2)
    assert len(series["/series/compute_time/step"][0]) == 4
    entities = {c.entity_path for c in chunks(path)}
    assert {"/phase", "/world/estimate", "/world/reference_now"} <= entities
    assert "failed: stopped: solver: 5 failed solves in a row" in read_verdict(path)
    assert read_application_id(path) == "stc_cip_hw_pushing"


def test_an_episode_recording_holds_its_verdict_and_tracking_error(tmp_path):
    """The closed-loop kind's read-back: its own application id, the verdict, and the tracking
    error to the reference with the episode's final error tolerance."""
    from pipeline.recording import read_application_id, read_verdict
    from pipeline.tasks.pushing.tracking import tracking_errors
    exp = load_experiment(DATA / "mpc_small.yaml")
    run_experiment(exp, tmp_path, only="nlp_stc", trial=0, quiet=True)
    row = load_table(tmp_path).iloc[0]
    path, traj = tmp_path / row.recording, np.load(tmp_path / row.trajectory_file)
    assert read_application_id(path) == "stc_cip_qs_mpc"
    assert read_verdict(path).startswith("## SUCCESS" if row.success else "## FAILED")
    series = read_series(path)
    np.testing.assert_allclose(series["/series/tracking_error/plant"][1][:, 0],
                               tracking_errors(traj["x_rollout"], traj["x_ref"]), atol=1e-9)
    tol = series["/series/tracking_error/final_tolerance"][1][:, 0]
    assert np.all(tol == exp.conditions[0].task.success.final_error_m)
