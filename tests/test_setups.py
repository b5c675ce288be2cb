"""The paper's table under several setups (report.setups): its schema's errors, the figures
per column, and the verdict on each claim with success counted both ways."""
import numpy as np
import pandas as pd
import pytest

from pipeline.config import Claim, ConfigError, load_experiment
from pipeline.setups import column_figures, judge, setups_layout, significance
from conftest import DATA

SETUPS = """
report:
  setups:
    columns: [A, B]
    paper_figures: [a, b]
    rows:
      mine: [a, b]
    claims:
      - {claim: "A is faster and more robust", better: A, than: B, faster: true,
         more_successful: true}
  paper:
    a: {time_avg_s: 1.0, success_rate: 0.9}
    b: {time_avg_s: 2.0, success_rate: 0.5}
"""


def _base() -> str:
    """qs_small.yaml with its conditions named a and b and no report."""
    text = (DATA / "qs_small.yaml").read_text()
    text = text.replace("name: stc_smooth-ipopt", "name: a").replace("name: cc-ipopt", "name: b")
    return text.replace("report: {baseline: cc-ipopt}", "")


def _rows(condition: str, converged, success, times, iterations) -> pd.DataFrame:
    n = len(times)
    return pd.DataFrame({"condition": condition, "trial": range(n), "solver_success": converged,
                         "success": success, "solver_time_s": times,
                         "iterations": iterations})


def test_column_figures_count_the_solvers_word_and_the_plan_checks_apart():
    d = _rows("a", [True, True, False], [True, False, False], [1.0, 3.0, 9.0], [10, 30, 5])
    f = column_figures(d)
    assert f["time_avg_s"] == 2.0 and f["time_max_s"] == 3.0       # converged runs only
    assert f["converged_rate"] == pytest.approx(2 / 3)
    assert f["success_rate"] == pytest.approx(1 / 3)
    assert f["ms_per_iteration"] == pytest.approx(100.0)


def test_a_claim_holds_only_when_every_criterion_holds():
    claim = Claim(claim="x", better="A", than="B", time_cut_above=0.7, success_ratio_above=2)
    ok, _ = judge(claim, {"time_avg_s": 5.19}, {"time_avg_s": 18.91}, 0.98, 0.37)
    assert ok
    ok, why = judge(claim, {"time_avg_s": 3.0}, {"time_avg_s": 3.01}, 0.91, 0.91)
    assert not ok and "time cut" in why and "success ratio" in why


def test_the_layout_shows_the_paper_beside_each_setup_and_judges_each_claim(tmp_path):
    path = tmp_path / "exp.yaml"
    path.write_text(_base() + SETUPS)
    exp = load_experiment(path)
    df = pd.concat([_rows("a", [True] * 4, [True, True, True, False], [1.0] * 4, [10] * 4),
                    _rows("b", [True, False, True, False], [True, False, False, False],
                          [2.0] * 4, [10] * 4)])
    text = "\n".join(setups_layout(df, exp))
    assert "| time avg (s) | the paper | 1 | 2 |" in text
    assert "| time avg (s) | mine | 1 | 2 |" in text
    rows = [line for line in text.splitlines() if line.startswith("| A is faster")]
    assert len(rows) == 3                       # the paper, then mine counted two ways
    assert all("| holds" in r and "does not hold" not in r for r in rows), rows
    assert "by the figures only (success p = " in rows[1]     # 4 trials: not significant


def test_a_claim_that_holds_on_the_figures_alone_says_so():
    claim = Claim(claim="x", better="A", than="B", faster=True, more_successful=True)
    assert significance(claim, 0.01, 0.001) == ""
    assert significance(claim, 0.3, 0.001) == ", by the figures only (success p = 0.3)"


def test_setups_naming_no_condition_or_the_wrong_count_are_refused(tmp_path):
    path = tmp_path / "exp.yaml"
    base = _base()
    path.write_text(base + SETUPS.replace("mine: [a, b]", "mine: [a, c]"))
    with pytest.raises(ConfigError, match="report.setups names 'c'"):
        load_experiment(path)
    path.write_text(base + SETUPS.replace("mine: [a, b]", "mine: [a]"))
    with pytest.raises(ConfigError, match="mine must name one condition for each of the 2"):
        load_experiment(path)
    path.write_text(base + SETUPS.replace("than: B", "than: C"))
    with pytest.raises(ConfigError, match="names C, not among the columns"):
        load_experiment(path)
