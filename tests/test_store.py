"""Cache and resume: finished trials survive kill -9; a changed source file invalidates keys;
rows with different columns consolidate into one table."""
import os
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from conftest import DATA, ROOT
from pipeline.config import load_experiment
from pipeline.runner import run_experiment
from pipeline.store import Store, load_table

PY = sys.executable


def test_cached_rerun_computes_nothing_and_force_recomputes(tmp_path):
    exp = load_experiment(DATA / "probe.yaml")
    first = run_experiment(exp, tmp_path, only="ok", quiet=True)
    again = run_experiment(exp, tmp_path, only="ok", quiet=True)
    forced = run_experiment(exp, tmp_path, only="ok", force=True, quiet=True)
    assert (first.computed, again.computed, again.cached, forced.computed) == (3, 0, 3, 3)


def test_killed_run_loses_nothing_finished_and_resumes(tmp_path):
    text = (DATA / "probe.yaml").read_text().replace("trials: 3", "trials: 12")
    exp_file = tmp_path / "probe.yaml"
    exp_file.write_text(text)
    out = tmp_path / "out"
    proc = subprocess.Popen([PY, "-m", "pipeline", "run", str(exp_file), "--only", "ok",
                             "--workers", "1", "--out", str(out)], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    store = Store(out / "probe")
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and len(list(store.rows_dir.glob("*.arrow"))
                                               if store.rows_dir.exists() else []) < 3:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    done = len(list(store.rows_dir.glob("*.arrow")))
    assert 3 <= done < 12, done
    summary = run_experiment(load_experiment(exp_file), out / "probe", only="ok", quiet=True)
    assert summary.cached == done and summary.computed == 12 - done
    assert len(load_table(out / "probe")) == 12


def key_in(tree, params):
    code = f"from pipeline.store import trial_key; print(trial_key({params!r}))"
    return subprocess.run([PY, "-c", code], cwd=tree, capture_output=True, text=True,
                          check=True).stdout.strip()


@pytest.mark.slow  # real time or a long run: make test-slow
def test_changed_source_file_changes_trial_key(tmp_path):
    tree = tmp_path / "tree"  # not a git work tree: every file under the code folders counts
    for d in ("common", "pipeline", "formulations", "solvers"):
        shutil.copytree(ROOT / d, tree / d, ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy2(ROOT / "pyproject.toml", tree / "pyproject.toml")
    params = {"experiment": "x", "trial": 0}
    before = key_in(tree, params)
    assert key_in(tree, params) == before
    with open(tree / "formulations" / "friction.py", "a") as f:
        f.write("\n# a change\n")
    assert key_in(tree, params) != before
    assert key_in(tree, {"experiment": "x", "trial": 1}) != key_in(tree, params)


def test_consolidated_table_keeps_rows_with_different_columns(tmp_path):
    store = Store(tmp_path)
    store.put("a", {"condition": "c", "trial": 1, "success": True, "iterations": 12,
                    "tracking_error_mean_m": 0.004, "failure_reason": ""})
    store.put("b", {"condition": "c", "trial": 0, "success": False, "iterations": -1,
                    "failure_reason": "ran past its time limit"})  # a failed row: fewer columns
    store.consolidate(["a", "b", "missing"])
    df = load_table(tmp_path)
    assert list(df.trial) == [0, 1] and df.iterations.dtype.kind == "i"
    assert np.isnan(df.tracking_error_mean_m[0]) and df.tracking_error_mean_m[1] == 0.004
    assert list(df.success) == [False, True]
