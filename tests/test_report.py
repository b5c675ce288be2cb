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


def test_an_experiment_without_a_baseline_names_none(tmp_path):
    """Regression: the provenance said "paired tests vs baseline `None`"."""
    (tmp_path / "exp.yaml").write_text((DATA / "qs_small.yaml").read_text().replace(
        "report: {baseline: cc-ipopt}", ""))
    exp = load_experiment(tmp_path / "exp.yaml")
    run_experiment(exp, tmp_path / "fresh", trials=1, quiet=True)
    _, md = write_report(exp, tmp_path / "fresh")
    assert "- success: 95% Wilson interval\n" in md and "None" not in md


def test_table_md_opens_with_the_papers_layout_and_ends_with_the_provenance(tmp_path):
    """table.md leads with the paper's table (report.setups), then the declared metrics; the
    full condition table is only in table.csv and table.tex."""
    text = (DATA / "qs_small.yaml").read_text().replace("report: {baseline: cc-ipopt}", """
report:
  baseline: cc-ipopt
  metrics: [mode_agreement]
  setups:
    columns: [STC, CC]
    paper_figures: [stc_smooth-ipopt, cc-ipopt]
    rows:
      ours: [stc_smooth-ipopt, cc-ipopt]
    claims:
      - {claim: "STC is faster", better: STC, than: CC, faster: true}
  paper:
    stc_smooth-ipopt: {time_avg_s: 1.0, success_rate: 0.9}
    cc-ipopt: {time_avg_s: 2.0, success_rate: 0.5}
""")
    (tmp_path / "exp.yaml").write_text(text)
    exp = load_experiment(tmp_path / "exp.yaml")
    run_experiment(exp, tmp_path / "fresh", trials=1, quiet=True)
    _, md = write_report(exp, tmp_path / "fresh")
    headings = [line for line in md.splitlines() if line.startswith("## ")]
    assert headings[0].startswith("## The paper's table")
    assert headings.index("## The declared metrics") < headings.index("## How these rows were made")
    assert headings[-1] == "## How these rows were made"
    declared = md.split("## The declared metrics")[1].split("\n\n")[1]
    assert declared.splitlines()[0] == ("| condition | trials | success_rate | time_avg_s | "
                                        "time_median_s | iterations_median | "
                                        "mode_agreement_mean | paper_time_avg_s | "
                                        "paper_success_rate |")
    assert "success_ci_low" not in md
    assert "success_ci_low" in (tmp_path / "fresh" / "table.csv").read_text()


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
