"""Waypoint-path targets (`task.reference: {kind: path}`): poses along the file's waypoints, turn
rate, duration, errors."""
import math

import numpy as np
import pytest

from conftest import DATA
from formulations.pusher_slider.model import SliderParams
from pipeline.tasks.pushing.targets import (CircleReference, LineReference, duration,
                                             path_pose, reference)
from pipeline.config import ConfigError, load_experiment

HOOK = DATA / "paths" / "hook.csv"


def test_path_pose_follows_the_waypoints_at_the_given_speed():
    s = np.r_[0.0, 0.05, 0.10, 0.10 + math.hypot(0.04, 0.01)]
    poses, omega = path_pose(s / 0.05, HOOK, 0.05)
    assert np.allclose(poses[:2], [[0.0, 0.05, 0.10, 0.14], [0.0, 0.0, 0.0, 0.01]])
    assert np.allclose(poses[2, :2], 0.0) and omega[0] == 0.0  # straight start
    mid = 0.5 * (math.atan2(0.01, 0.04) + math.atan2(0.02, 0.03))
    assert poses[2, 3] == pytest.approx(mid)
    assert omega[2] > 0  # turning left


def test_path_reference_duration_and_nominal_inputs():
    exp = load_experiment(DATA / "path_small.yaml")
    ref = exp.conditions[0].task.reference
    length = 0.10 + math.hypot(0.04, 0.01) + math.hypot(0.03, 0.02)
    assert duration(ref) == pytest.approx(length / 0.05)
    x, u = reference(ref, np.array([0.0, duration(ref) + 1.0]), SliderParams())
    assert np.allclose(x[:2, 1], [0.17, 0.03])
    assert u[0, 0] > 0 and np.allclose(u[:, 1], 0.0)  # pushing while moving, at rest after


def test_a_reference_that_continues_past_its_end_keeps_moving_and_ends_at_the_same_time():
    """`after_end: continue`: one second past the end the path is one second further along its
    last heading (the line along +x, the path along its last segment, the circle round) with
    the moving push; `hold` (the default) stands at the end with no push."""
    exp = load_experiment(DATA / "path_small.yaml")
    path = exp.conditions[0].task.reference
    carried = path.model_copy(update={"after_end": "continue"})
    end = duration(path)
    assert duration(carried) == end
    held_x, held_u = reference(path, np.array([end, end + 1.0]), SliderParams())
    x, u = reference(carried, np.array([end, end + 1.0]), SliderParams())
    last = math.atan2(0.02, 0.03)
    assert np.allclose(x[:2, 1] - x[:2, 0], 0.05 * np.array([math.cos(last), math.sin(last)]))
    assert np.allclose(held_x[:, 1], held_x[:, 0]) and np.allclose(held_u[:, 1], 0.0)
    assert u[0, 1] == pytest.approx(u[0, 0]) and u[0, 1] > 0
    line = LineReference(kind="line", length_m=0.5, speed_mps=0.05, after_end="continue")
    assert reference(line, np.array([11.0]), SliderParams())[0][0, 0] == pytest.approx(0.55)
    circle = CircleReference(kind="circle", radius_m=0.15, laps=1, angular_velocity_radps=0.3,
                             after_end="continue")
    turned = reference(circle, np.array([duration(circle) + 1.0]), SliderParams())[0][2, 0]
    assert turned == pytest.approx(2 * math.pi + 0.3)


@pytest.mark.parametrize("text, said", [
    ("x,y\n0,0\n1,0\n", "bad.csv: row 1: expected a header naming columns x_m and y_m"),
    ("x_m,y_m\n", "bad.csv: 0 waypoint(s); expected at least two"),
    ("", "bad.csv: empty; expected a header"),
    ("x_m;y_m\n0;0\n1;0\n", "bad.csv: row 1: columns separated by ';'; expected ','"),
    ("x_m,y_m\n0,0\n\n0.1,abc\n", "bad.csv: row 4: expected numbers under x_m and y_m"),
    ("x_m,y_m\n0,0\n0.1,0\n0.1,0\n", "bad.csv: rows 3 and 4: the same point twice"),
    ("x_m,y_m\n0,0\n0.1,0\n0,0\n", "bad.csv: row 3: the path turns by 180 deg"),
    ("x_m,y_m\n0,0\n0.1,nan\n", "bad.csv: row 3: a waypoint that is not finite"),
])
def test_bad_waypoint_file_is_named_with_its_row(tmp_path, text, said):
    bad = tmp_path / "bad.csv"
    bad.write_text(text)
    with pytest.raises(ValueError) as err:
        path_pose(np.array([0.0]), bad, 0.1)
    assert said in str(err.value), str(err.value)


def test_a_waypoint_file_with_a_bom_and_crlf_line_ends_reads_as_written(tmp_path):
    path = tmp_path / "bom.csv"
    path.write_bytes(b"\xef\xbb\xbfx_m,y_m\r\n0,0\r\n0.1,0\r\n0.2,0.01\r\n")
    poses, _ = path_pose(np.array([0.0, 2.0]), path, 0.05)
    assert np.allclose(poses[:2, 1], [0.1, 0.0])


def test_missing_data_file_is_a_config_error_naming_the_key(tmp_path):
    text = (DATA / "path_small.yaml").read_text().replace("paths/hook.csv", "paths/none.csv")
    exp_file = tmp_path / "exp.yaml"
    exp_file.write_text(text)
    with pytest.raises(ConfigError) as err:
        load_experiment(exp_file)
    assert "reference.path.file" in str(err.value) and "data file not found" in str(err.value)
    assert str(tmp_path / "paths" / "none.csv") in str(err.value)
