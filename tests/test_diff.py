"""`pipeline diff`: trial by trial against a reference, exit 1 naming what differs."""
import fnmatch

import pandas as pd
import pytest
import yaml

from conftest import DATA, ROOT
from pipeline.cli import main
from pipeline.config import load_experiment
from pipeline.diff import IRREPRODUCIBLE, diff_trials, not_compared, values_differ
from pipeline.runner import run_experiment
from pipeline.store import TABLE


def _two_runs(tmp_path_factory, only: str):
    """Two runs of the probe experiment's `only` conditions: fresh and reference roots."""
    root = tmp_path_factory.mktemp("diff")
    exp = load_experiment(DATA / "probe.yaml")
    for name in ("fresh", "ref"):
        run_experiment(exp, root / name / "probe", only=only, quiet=True)
    return root


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """ok and raises, fresh and reference."""
    return _two_runs(tmp_path_factory, "[or]*")


@pytest.fixture(scope="module")
def runs_with_hangs(tmp_path_factory):
    """ok, raises and hangs (each hang waits for its time limit), fresh and reference."""
    return _two_runs(tmp_path_factory, "[ohr]*")


def diff(runs, capsys, *extra) -> tuple[int, str]:
    code = main(["diff", str(DATA / "probe.yaml"), "--out", str(runs / "fresh"),
                 "--reference", str(runs / "ref"), *extra])
    return code, capsys.readouterr().out


@pytest.mark.slow  # real time or a long run: make test-slow
def test_two_runs_agree_apart_from_times_and_timeouts(runs_with_hangs, capsys):
    code, out = diff(runs_with_hangs, capsys)
    assert code == 0, out
    assert "compared 6 trials" in out and "0 differ" in out
    assert "hangs trial 0: fresh timeout, reference timeout" in out  # listed apart


def test_doctored_reference_row_fails_naming_trial_and_column(runs, capsys, tmp_path):
    ref = pd.read_parquet(runs / "ref" / "probe" / TABLE)
    doctored = tmp_path / "ref" / "probe"
    doctored.mkdir(parents=True)
    row = (ref.condition == "ok") & (ref.trial == 1)
    ref.loc[row, "value"] *= 1 + 1e-5
    ref.to_parquet(doctored / TABLE)
    code = main(["diff", str(DATA / "probe.yaml"), "--out", str(runs / "fresh"),
                 "--reference", str(tmp_path / "ref")])
    out = capsys.readouterr().out
    assert code == 1
    assert "DIFFERS ok trial 1:" in out and "value: fresh" in out and "1 differ" in out
    # the selection: trial 0 only, or another condition, agrees
    assert main(["diff", str(DATA / "probe.yaml"), "--out", str(runs / "fresh"),
                 "--reference", str(tmp_path / "ref"), "--trials", "1"]) == 0
    assert main(["diff", str(DATA / "probe.yaml"), "--out", str(runs / "fresh"),
                 "--reference", str(tmp_path / "ref"), "--only", "raises"]) == 0


def test_a_row_listed_irreproducible_is_left_out_and_named(runs, capsys, tmp_path):
    ref = pd.read_parquet(runs / "ref" / "probe" / TABLE)
    (tmp_path / "ref" / "probe").mkdir(parents=True)
    ref.loc[(ref.condition == "ok") & (ref.trial == 1), "value"] += 1.0
    ref.to_parquet(tmp_path / "ref" / "probe" / TABLE)
    (tmp_path / "ref" / IRREPRODUCIBLE).write_text(
        "probe:\n  - {condition: o*, trials: [1], reason: depends on the moon}\n")
    code = main(["diff", str(DATA / "probe.yaml"), "--out", str(runs / "fresh"),
                 "--reference", str(tmp_path / "ref")])
    out = capsys.readouterr().out
    assert code == 0 and "ok trial 1: depends on the moon" in out   # a pattern names it
    assert "raises trial 1: depends" not in out


def test_the_shipped_irreproducible_list_names_reference_rows():
    listed = yaml.safe_load((ROOT / "results" / "reference" / IRREPRODUCIBLE).read_text())
    for experiment, entries in listed.items():
        table = pd.read_parquet(ROOT / "results" / "reference" / experiment / TABLE)
        for e in entries:
            rows = table[[fnmatch.fnmatchcase(c, e["condition"]) for c in table.condition]]
            assert set(e["trials"]) <= set(rows.trial), (experiment, e)
            assert e["reason"].strip()


def test_missing_fresh_trials_fail_and_new_conditions_do_not(runs, capsys):
    ref = pd.read_parquet(runs / "ref" / "probe" / TABLE)
    fresh = ref[ref.trial < 2]
    result = diff_trials("probe", fresh, ref)
    assert not result.ok and ("ok", 2) in result.missing_fresh
    assert diff_trials("probe", ref, fresh).ok  # a fresh trial the reference lacks: listed


@pytest.mark.parametrize("a, b, differ", [
    (1.0, 1.0 + 1e-7, False), (1.0, 1.0 + 1e-5, True), (float("nan"), float("nan"), False),
    (float("nan"), 0.0, True), (True, True, False), (True, 1.0, True), ("a", "a", False),
    (12, 12, False), (12, 13, True), (0.0, 1e-300, True), (None, float("nan"), False)])
def test_cell_comparison(a, b, differ):
    assert values_differ(a, b, 1e-6) is differ


@pytest.mark.parametrize("name, compared", [
    ("wall_time_s", False), ("time_limit_s", True), ("closed_loop_replans_in_budget", False),
    ("deadline_misses", False), ("closed_loop_replans", True), ("replay_final_error", True)])
def test_wall_clock_measures_are_not_compared(name, compared):
    """A share of re-plans solved within their budget moves with the machine's speed, as a
    time does (a rerun found 1 of 18 against 2 of 18 with every other column equal)."""
    assert not_compared(name) is not compared
