"""The three-way table (pipeline.tasks.arm_execution_ways): a variant's column paired with
today's by formulation and solver, and the goals each way reaches."""
from pathlib import Path

import pandas as pd

from pipeline.config import load_experiment
from pipeline.tasks.arm_execution_ways import today_of, ways, ways_markdown

ROOT = Path(__file__).resolve().parents[1] / "experiments"


def test_each_variant_column_is_paired_with_todays_of_the_same_formulation_and_solver():
    today = load_experiment(ROOT / "table1_friction.yaml")
    for name in ("table1_gap_rate_friction.yaml", "table1_trapezoidal_friction.yaml"):
        variant = load_experiment(ROOT / name)
        assert [today_of(c, today.conditions).name for c in variant.conditions] == \
            ["ipopt_stc", "ipopt_cc"]


def test_the_three_ways_count_goals_over_all_plans_and_over_the_passing_ones():
    today = load_experiment(ROOT / "table1_friction.yaml")
    variant = load_experiment(ROOT / "table1_gap_rate_friction.yaml")
    closed = load_experiment(ROOT / "table1_closed_loop_friction.yaml")

    def rows(condition, success, prefix, reached, error):
        return pd.DataFrame({"condition": condition, "trial": [0, 1, 2], "success": success,
                             f"{prefix}_success": reached, f"{prefix}_final_error": error})
    out = ways(today, rows("ipopt_stc", [True, True, False], "replay", [False, True, True],
                           [0.2, 0.01, 0.03]),
               variant, rows("ipopt_stc_gap_rate", [True, False, True], "replay",
                             [True, False, False], [0.04, 0.1, 0.1]),
               closed, pd.concat([rows("ipopt_stc_gap_rate", [True, False, True],
                                       "closed_loop", [True, True, True], [0.01, 0.02, 0.03]),
                                  rows("ipopt_cc_gap_rate", [True] * 3, "closed_loop",
                                       [True] * 3, [0.0] * 3)]))
    assert len(out) == 1                    # ipopt_cc has no rows in today's or the variant's
    r = out[0]
    assert (r["condition"], r["today"]) == ("ipopt_stc_gap_rate", "ipopt_stc")
    assert r["open_today"][:4] == (2, 3, 1, 2)
    assert r["open_variant"][:4] == (1, 3, 1, 2)
    assert r["closed_loop"][:4] == (3, 3, 2, 2)
    text = "\n".join(ways_markdown([("friction", out)]))
    assert "| friction | ipopt_stc_gap_rate (ipopt_stc) | 2 of 3 | 1 of 2 | 0.08 | 1 of 3 | " \
           "1 of 2 | 0.08 | 3 of 3 | 2 of 2 | 0.02 |" in text


def test_a_further_closed_loop_column_of_a_variant_gets_its_own_row_with_its_own_replay():
    today = load_experiment(ROOT / "table1_friction.yaml")
    variant = load_experiment(ROOT / "table1_gap_rate_friction.yaml")
    closed = load_experiment(ROOT / "table1_closed_loop_friction.yaml")
    trials = [0, 1]

    def rows(condition, **columns):
        return pd.DataFrame({"condition": condition, "trial": trials, "success": True,
                             **columns})
    replay = {"replay_success": [False, False], "replay_final_error": [0.2, 0.2]}
    out = ways(today, rows("ipopt_stc", **replay), variant, rows("ipopt_stc_gap_rate", **replay),
               closed, rows("ipopt_stc_gap_rate_on_face", replay_success=[True, False],
                            replay_final_error=[0.01, 0.1], closed_loop_success=[True, True],
                            closed_loop_final_error=[0.01, 0.02]))
    assert [(r["condition"], r["today"]) for r in out] == \
        [("ipopt_stc_gap_rate", "ipopt_stc"), ("ipopt_stc_gap_rate_on_face", "ipopt_stc")]
    assert out[1]["open_today"][:2] == (0, 2)
    assert out[1]["open_variant"][:2] == (1, 2)           # the column's own plans, open loop
    assert out[1]["closed_loop"][:2] == (2, 2)


def test_a_variant_column_without_a_closed_loop_of_its_name_gets_a_row_with_it_not_run():
    """No closed-loop experiment (SNOPT's variant), and one that has only a further column of
    the variant (the paper setup's): the variant's own column keeps its row, its closed loop
    not run."""
    today = load_experiment(ROOT / "table1_friction.yaml")
    variant = load_experiment(ROOT / "table1_gap_rate_friction.yaml")
    closed = load_experiment(ROOT / "table1_closed_loop_friction.yaml")

    def rows(condition, **columns):
        return pd.DataFrame({"condition": condition, "trial": [0, 1], "success": True,
                             "replay_success": [False, True], "replay_final_error": [0.2, 0.0],
                             **columns})
    alone = ways(today, rows("ipopt_stc"), variant, rows("ipopt_stc_gap_rate"))
    assert [(r["condition"], r["closed_loop"]) for r in alone] == [("ipopt_stc_gap_rate", None)]
    assert alone[0]["open_variant"][:2] == (1, 2)
    further = ways(today, rows("ipopt_stc"), variant, rows("ipopt_stc_gap_rate"), closed,
                   rows("ipopt_stc_gap_rate_on_face", closed_loop_success=[True, True],
                        closed_loop_final_error=[0.0, 0.0]))
    assert [(r["condition"], r["closed_loop"] is None) for r in further] == \
        [("ipopt_stc_gap_rate", True), ("ipopt_stc_gap_rate_on_face", False)]
    assert "| ipopt_stc_gap_rate (ipopt_stc) | 1 of 2 | 1 of 2 | 0.1 | 1 of 2 | 1 of 2 | 0.1 | " \
           "not run | – | – |" in "\n".join(ways_markdown([("friction", alone)]))
