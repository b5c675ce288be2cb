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
