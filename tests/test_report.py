"""Report files and their provenance header (the diff against references: test_diff.py)."""
from conftest import DATA
from pipeline.config import load_experiment
from pipeline.report import write_report
from pipeline.runner import run_experiment


def test_report_files(tmp_path):
    exp = load_experiment(DATA / "qs_small.yaml")
    run_experiment(exp, tmp_path / "fresh", trials=1, quiet=True)
    md, text = write_report(exp, tmp_path / "fresh")
    for suffix in ("md", "csv", "tex"):
        assert (tmp_path / "fresh" / f"table.{suffix}").exists()
    assert "stc_smooth-ipopt" in text and "git " in text and "shift 0.01 s" in text


def test_table1_layout_gives_converged_and_successful_times_with_the_papers_figures():
    """The paper's layout: times over solver-converged runs beside the paper's, and over
    successful runs; the rates in percent."""
    import pandas as pd

    from pipeline.report import paired_tests
    from pipeline.tasks.arm_table1_layout import table1_layout

    exp = load_experiment(DATA.parents[1] / "experiments" / "table1_friction.yaml")
    rows = [("ipopt_stc", True, True, 1.0), ("ipopt_stc", True, False, 3.0),
            ("ipopt_stc", False, False, 100.0), ("ipopt_cc", True, True, 2.0),
            ("ipopt_cc", True, True, 4.0), ("ipopt_cc", True, True, 6.0)]
    df = pd.DataFrame(rows, columns=["condition", "solver_success", "success", "solver_time_s"])
    df["trial"] = [0, 1, 2, 0, 1, 2]
    text = "\n".join(table1_layout(df, exp))
    assert "| time avg over converged runs (s) | 2.00 (20.09) | 4.00 (25.85) |" in text
    assert "| time avg over successful runs (s) | 1.00 | 4.00 |" in text
    assert "| converged rate | 67% | 100% |" in text
    assert "| success rate | 33% (99%) | 100% (90%) |" in text
    pairs = "\n".join(paired_tests(df, exp))
    assert "| ipopt_stc | ipopt_cc | 3 | 0.33 | 1.00 |" in pairs
