"""The impulse-consistency check of a Table 1 plan (pipeline.tasks.arm_impulses): a force over a
step needs contact for most of the step, and the box may not leave faster than the tip."""
from types import SimpleNamespace

import numpy as np
import pytest

from pipeline.tasks.arm_impulses import ImpulseCheck, contact_fraction, impulse_metrics

SUCCESS = SimpleNamespace(force_tol_n=1e-3, contact_tol_m=1e-3)


@pytest.mark.parametrize("start, end, fraction", [
    (0.0, 0.0, 1.0), (0.02, 0.01, 0.0), (0.029, 0.0, 1 / 29), (0.0, 0.002, 0.5),
    (0.0005, 0.0008, 1.0)])
def test_the_contact_fraction_reads_the_gap_as_linear_over_the_step(start, end, fraction):
    assert contact_fraction(np.array([start]), np.array([end]), 1e-3)[0] == \
        pytest.approx(fraction)


def _push(gap_start: float, box_speed: float, tip_step_m: float, h: float = 0.05,
          position_update: str = "backward_euler", tip_end_speed: float = 0.0):
    """One pair on the -x face (inward normal +x), two steps: no force, then 25.5 N over a
    step whose gap closes from `gap_start` to 0, the tip moving `tip_step_m` along +x and the
    box at `box_speed` (m/s) at its end."""
    traj = {"fn_0": np.array([0.0, 25.5]), "ft_0": np.zeros((2, 2)),
            "v_box": np.array([[0.0, 0.0, box_speed], [0.0, 0.0, 0.0]])}
    tip = np.array([[0.0, 0.0, 0.1], [0.0, 0.0, 0.1], [tip_step_m, 0.0, 0.1]])
    geo = {"phi": np.array([[0.05, gap_start, 0.0]]), "skeleton": tip[:, :, None],
           "pair_normal": np.tile(np.array([1.0, 0.0, 0.0])[None, :, None], (3, 1, 1)),
           "pair_point": np.zeros((3, 3, 1)), "box_centre": np.zeros((3, 3)),
           "separation": np.array([[0.0, 0.0, box_speed - tip_end_speed]])}
    return impulse_metrics(ImpulseCheck(), SUCCESS, h, traj, geo, ["-x"], rotation=False,
                           position_update=position_update)


def test_a_force_across_a_closing_gap_with_the_box_outrunning_the_tip_is_named():
    """The larger box's plan: 25.5 N over a step whose gap closes from 2.9 cm, the box leaving
    at 1.22 m/s behind a tip that moved 2.9 cm in the 50 ms step (0.58 m/s)."""
    m = _push(gap_start=0.029, box_speed=1.22, tip_step_m=0.029)
    assert not m["impulse_consistent"]
    assert m["impulse_contact_fraction_min"] == pytest.approx(1 / 29)
    assert m["impulse_separation_speed_max_mps"] == pytest.approx(1.22 - 0.58)
    assert m["impulse_violation"].startswith("pair 0 (-x face), step 1-2: 25.5 N in contact 3%")
    assert "leaves at 1.22 m/s along the push, the tip follows at 0.58 m/s" in \
        m["impulse_violation"]


def test_a_push_in_contact_with_the_box_at_the_tips_speed_is_consistent():
    m = _push(gap_start=0.0, box_speed=0.4, tip_step_m=0.02)  # 0.4 m/s both
    assert m["impulse_consistent"] and m["impulse_violation"] == ""
    assert m["impulse_contact_fraction_min"] == 1.0
    assert m["impulse_separation_speed_max_mps"] == pytest.approx(0.0, abs=1e-12)


def test_under_the_trapezoidal_rule_a_box_thrown_at_twice_the_tips_mean_speed_is_named():
    """The box from rest to 0.8 m/s over a step in contact, the tip 2 cm on (a mean 0.4 m/s,
    the box's own mean under the trapezoidal rule) and 0.4 m/s at the step's end: an elastic
    throw, the box leaving the tip at 0.4 m/s; with the tip at 0.8 m/s at the end it is
    consistent."""
    thrown = _push(gap_start=0.0, box_speed=0.8, tip_step_m=0.02,
                   position_update="trapezoidal", tip_end_speed=0.4)
    assert not thrown["impulse_consistent"]
    assert thrown["impulse_separation_speed_max_mps"] == pytest.approx(0.4)
    assert "leaves at 0.8 m/s along the push, the tip follows at 0.4 m/s" in \
        thrown["impulse_violation"]
    pushed = _push(gap_start=0.0, box_speed=0.8, tip_step_m=0.02,
                   position_update="trapezoidal", tip_end_speed=0.8)
    assert pushed["impulse_consistent"]
