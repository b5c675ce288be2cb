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
