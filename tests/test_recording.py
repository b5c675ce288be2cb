"""A recording read back equals the trial's stored trajectory."""
import numpy as np

from conftest import DATA
from pipeline.config import load_experiment
from pipeline.recording import read_series, read_strips
from pipeline.tasks.pushing.recording import footprint
from pipeline.runner import run_experiment
from pipeline.store import load_table


def test_recording_matches_stored_trajectory(tmp_path):
    exp = load_experiment(DATA / "qs_small.yaml")
    run_experiment(exp, tmp_path, only="stc_*", trial=0, quiet=True)
    row = load_table(tmp_path).iloc[0]
    traj = np.load(tmp_path / row.trajectory_file)
    series = read_series(tmp_path / row.recording)
    for name in ("x_plan", "x_rollout", "x_ref"):
        t, v = series[f"/series/state/{name}"]
        np.testing.assert_allclose(t, traj["time_s"], atol=1e-9)
        np.testing.assert_allclose(v.T, traj[name], rtol=1e-12, atol=1e-15)
    _, force = series["/series/force"]
    np.testing.assert_allclose(force.T, traj["u_plan"][:2])
    _, slip = series["/series/slip"]
    np.testing.assert_allclose(slip[:, 0], traj["u_plan"][2])
    _, mode = series["/series/mode"]
    np.testing.assert_array_equal(mode.T, np.vstack([traj["mode_plan"], traj["mode_plant"]]))
    x = traj["x_rollout"]
    outlines = [footprint(x[:, k], float(traj["slider_side_m"])) for k in range(x.shape[1])]
    np.testing.assert_allclose(read_strips(tmp_path / row.recording, "/world/slider"), outlines,
                               atol=1e-6)  # float32 in the file
    # the row agrees with the trajectory it came from
    final = traj["x_rollout"][:2, -1]
    goal = np.array([row.goal_x, row.goal_y])
    assert np.hypot(*(final - goal)) == row.final_position_error_m
