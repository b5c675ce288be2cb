"""Report files, the overall REPORT.md section and the diff against reference results."""
from conftest import DATA
from pipeline.config import load_experiment
from pipeline.diff import diff_tables
from pipeline.report import write_report
from pipeline.runner import run_experiment


def test_report_files_and_diff_against_a_reference(tmp_path):
    exp = load_experiment(DATA / "qs_small.yaml")
    run_experiment(exp, tmp_path / "fresh", trials=1, quiet=True)
    run_experiment(exp, tmp_path / "ref", trials=1, only="cc-*", quiet=True)
    md, text = write_report(exp, tmp_path / "fresh")
    for suffix in ("md", "csv", "tex"):
        assert (tmp_path / "fresh" / f"table.{suffix}").exists()
    assert "stc_smooth-ipopt" in text and "git " in text and "shift 0.01 s" in text
    out = diff_tables(exp, tmp_path / "fresh", tmp_path / "ref")
    lines = {l.split("|")[1].strip(): l for l in out.splitlines() if l.startswith("| ")}
    assert "cc-ipopt" in lines and "stc_smooth-ipopt" in lines
    assert "1 / 1" in lines["cc-ipopt"]            # trials, fresh / reference
    assert "/ nan" in lines["stc_smooth-ipopt"]    # not in the reference
