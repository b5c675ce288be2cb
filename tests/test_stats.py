"""Report statistics against values computed by hand."""
import math

import numpy as np
import pandas as pd
import pytest

from conftest import DATA
from pipeline.config import load_experiment
from pipeline.report import condition_table
from pipeline.stats import mcnemar_exact, shifted_geometric_mean, wilcoxon_signed_rank, wilson_interval


def test_wilson_interval_by_hand():
    # 8 of 10, z = 1.96: centre (0.8 + 0.19208) / 1.38416, half 1.96 sqrt(0.016 + 0.0009604) / 1.38416
    lo, hi = wilson_interval(8, 10)
    centre = (0.8 + 1.959964**2 / 20) / (1 + 1.959964**2 / 10)
    half = 1.959964 * math.sqrt(0.8 * 0.2 / 10 + 1.959964**2 / 400) / (1 + 1.959964**2 / 10)
    assert (lo, hi) == pytest.approx((centre - half, centre + half))
    assert (lo, hi) == pytest.approx((0.4902, 0.9433), abs=1e-4)


def test_shifted_geometric_mean_by_hand():
    # (1 + 1)(3 + 1)(7 + 1) = 64, cube root 4, minus the shift 1
    assert shifted_geometric_mean(np.array([1.0, 3.0, 7.0]), 1.0) == pytest.approx(3.0)


def test_mcnemar_exact_by_hand():
    # discordant 1 vs 6: p = 2 * P(X <= 1), X ~ Bin(7, 1/2) = 2 * 8/128
    assert mcnemar_exact(1, 6) == pytest.approx(16 / 128)
    assert mcnemar_exact(0, 0) == 1.0


def test_wilcoxon_by_hand():
    # differences 1, 2, 3, 4, 5 all positive: exact two-sided p = 2 / 2^5
    x = np.array([2.0, 4.0, 6.0, 8.0, 10.0])
    y = x - np.array([1.0, 2.0, 3.0, 4.0, 5.0])
    assert wilcoxon_signed_rank(x, y) == pytest.approx(2 / 32)


def test_condition_table_by_hand():
    exp = load_experiment(DATA / "qs_small.yaml")  # baseline cc-ipopt, time limit 30 s, shift 0.01
    rows = []
    for cond, succ, times in (("stc_smooth-ipopt", [1, 1, 1, 0], [0.1, 0.2, 0.3, 5.0]),
                              ("cc-ipopt", [1, 0, 0, 0], [0.4, 0.5, 0.6, 0.7])):
        for i, (s, t) in enumerate(zip(succ, times)):
            rows.append({"condition": cond, "trial": i, "success": bool(s), "solver_time_s": t,
                         "formulation": "f", "solver": "ipopt", "iterations": 10 + i,
                         "status": "ok"})
    table = condition_table(pd.DataFrame(rows), exp).set_index("condition")
    stc = table.loc["stc_smooth-ipopt"]
    assert stc.success_rate == 0.75 and stc.trials == 4
    assert stc.time_avg_s == pytest.approx(0.2) and stc.time_min_s == 0.1 and stc.time_max_s == 0.3
    assert stc.time_median_s == pytest.approx(0.2)
    expected_sgm = math.exp(np.mean(np.log([0.11, 0.21, 0.31, 30.01]))) - 0.01
    assert stc.time_sgm_all_s == pytest.approx(expected_sgm)
    assert stc.mcnemar_p_vs_baseline == pytest.approx(mcnemar_exact(2, 0))
    assert stc.iterations_median == 11.5


def test_iterations_median_leaves_out_trials_killed_at_the_limit():
    """A trial killed at its time limit records -1 iterations (no count); the median is over
    the trials that report one, and NaN when none does."""
    exp = load_experiment(DATA / "qs_small.yaml")
    rows = [{"condition": "stc_smooth-ipopt", "trial": i, "success": it > 0, "solver_time_s": 1.0,
             "formulation": "f", "solver": "ipopt", "iterations": it,
             "status": "ok" if it > 0 else "timeout"} for i, it in enumerate([-1, -1, 30, 50])]
    rows += [{"condition": "cc-ipopt", "trial": i, "success": False, "solver_time_s": float("nan"),
              "formulation": "f", "solver": "ipopt", "iterations": -1, "status": "timeout"}
             for i in range(2)]
    table = condition_table(pd.DataFrame(rows), exp).set_index("condition")
    assert table.loc["stc_smooth-ipopt"].iterations_median == 40
    assert np.isnan(table.loc["cc-ipopt"].iterations_median)
