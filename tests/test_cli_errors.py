"""Bad command-line values and damaged results files: one line naming the flag or the file,
exit 2, nothing written, no traceback."""
import subprocess
import sys

import pandas as pd
import pytest

from conftest import DATA, ROOT
from pipeline.cli import main
from pipeline.config import load_experiment
from pipeline.runner import run_experiment
from pipeline.store import TABLE, Store

PROBE = str(DATA / "probe.yaml")


@pytest.mark.parametrize("command, flags, named", [
    ("run", ["--trials", "-1"], "argument --trials: expected an integer >= 1, got -1"),
    ("run", ["--trials", "0"], "argument --trials: expected an integer >= 1, got 0"),
    ("run", ["--trials", "many"], "argument --trials: expected an integer >= 1, got 'many'"),
    ("run", ["--trial", "-2"], "argument --trial: expected an integer >= 0, got -2"),
    ("run", ["--trial", "1000000"], "argument --trial: 1000000 is beyond probe's trials 0..2"),
    ("run", ["--workers", "0"], "argument --workers: expected an integer >= 1, got 0"),
    ("run", ["--workers", "-3"], "argument --workers: expected an integer >= 1, got -3"),
    ("run", ["--trials", "2", "--trial", "1"], "arguments --trials and --trial"),
    ("run", ["--only", "nothing*"], "argument --only: 'nothing*' matches no condition"),
    ("check", ["--only", "nothing*"], "argument --only: 'nothing*' matches no condition"),
    ("diff", ["--rtol", "0"], "argument --rtol: expected a number > 0, got 0"),
    ("run", ["--out", str(ROOT / "results" / "reference")], "argument --out:"),
    ("run", ["--live"], "--live applies to experiments of task kind hw_pushing, not "),
    ("run", ["--rig", "sim"], "--rig applies to experiments of task kind hw_pushing, not"),
])
def test_bad_value_is_one_line_naming_the_flag_and_writes_nothing(tmp_path, capsys, command,
                                                                  flags, named):
    args = [command, PROBE, *flags] + ([] if "--out" in flags else ["--out", str(tmp_path)])
    assert main(args) == 2
    err = capsys.readouterr().err
    assert named in err and len(err.strip().splitlines()) == 1, err
    assert not any(tmp_path.iterdir())


def test_damaged_row_is_named_moved_aside_and_recomputed(tmp_path, capsys):
    exp = load_experiment(DATA / "probe.yaml")
    run_experiment(exp, tmp_path / "probe", only="ok", quiet=True)
    store = Store(tmp_path / "probe")
    victim = sorted(store.rows_dir.glob("*.arrow"))[1]
    victim.write_bytes(victim.read_bytes()[:100])  # truncated
    assert main(["run", PROBE, "--only", "ok", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "1 computed, 2 cached" in out and "1 damaged rows recomputed" in out
    aside = list((store.rows_dir / "damaged").glob("*.arrow"))
    assert len(aside) == 1 and aside[0].name.startswith(victim.stem) and str(aside[0]) in out
    assert victim.exists() and len(store.rows()) == 3


@pytest.mark.slow  # real time or a long run: make test-slow
def test_damaged_table_report_names_the_file_and_run_rebuilds_it(tmp_path):
    exp = load_experiment(DATA / "probe.yaml")
    run_experiment(exp, tmp_path / "probe", only="ok", quiet=True)
    table = tmp_path / "probe" / TABLE
    table.write_bytes(table.read_bytes()[:-200])
    cmd = [sys.executable, "-m", "pipeline", "report", PROBE, "--out", str(tmp_path)]
    out = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert f"{table} cannot be read" in out.stderr and "rebuilds it" in out.stderr
    run = subprocess.run([sys.executable, "-m", "pipeline", "run", PROBE, "--only", "ok",
                          "--out", str(tmp_path)], cwd=ROOT, capture_output=True, text=True)
    assert run.returncode == 0 and "0 computed, 3 cached" in run.stdout
    assert subprocess.run(cmd, cwd=ROOT, capture_output=True).returncode == 0


def test_report_before_any_run_says_so(tmp_path, capsys):
    assert main(["report", PROBE, "--out", str(tmp_path)]) == 2
    assert "does not exist: run the experiment first" in capsys.readouterr().err


@pytest.mark.slow  # real time or a long run: make test-slow
def test_ctrl_c_keeps_every_finished_row_marks_the_cut_trial_and_exits_130(tmp_path):
    import os
    import signal
    import time
    variant = tmp_path / "probe_slow.yaml"
    variant.write_text(f"extends: {DATA / 'probe.yaml'}\nname: probe_slow\ntrials: 4\n"
                       "time_limit_s: 60\ncondition_changes:\n  ok: {formulation: "
                       "{sleep_s: 2.0}}\n")
    command = [sys.executable, "-m", "pipeline", "run", str(variant), "--only", "ok",
               "--workers", "1", "--out", str(tmp_path)]
    # a terminal's process takes SIGINT by default; a test run launched in the background
    # inherits it ignored, which Python then keeps
    run = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True, start_new_session=True,
                           preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    rows = tmp_path / "probe_slow" / "rows"
    deadline = time.monotonic() + 120
    while not (rows.exists() and list(rows.glob("*.arrow"))) and time.monotonic() < deadline:
        time.sleep(0.1)
    time.sleep(0.5)                                   # the second trial under way
    os.killpg(run.pid, signal.SIGINT)                 # as a terminal's Ctrl-C does
    out, err = run.communicate(timeout=60)
    assert run.returncode == 130, err
    assert "Traceback" not in err and err.strip().splitlines()[-1].startswith("interrupted: ")
    table = pd.read_parquet(tmp_path / "probe_slow" / TABLE)
    assert set(table.status) == {"ok", "interrupted"}, table.status
    assert (table.status == "interrupted").sum() == 1
    again = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert again.returncode == 0 and "3 computed, 1 cached" in again.stdout, again.stdout


def test_a_directory_or_a_binary_file_given_as_the_yaml_is_named(tmp_path, capsys):
    binary = tmp_path / "exp.yaml"
    binary.write_bytes(b"\xff\xfe name: x\n")
    for path, said in ((tmp_path, "a directory; expected an experiment YAML file"),
                       (binary, "not UTF-8 text")):
        assert main(["check", str(path)]) == 2
        err = capsys.readouterr().err
        assert f"{path}: {said}" in err and "Traceback" not in err, err


@pytest.mark.parametrize("flags, named", [
    (["--address", "notaurl"], "argument --address: expected tcp://HOST:PORT"),
    (["--address", "tcp://127.0.0.1:9"], "argument --address: no Dask scheduler answers at "
                                         "tcp://127.0.0.1:9"),
])
def test_a_dask_address_is_checked_before_anything_is_written(tmp_path, capsys, flags, named):
    assert main(["run", PROBE, "--only", "ok", "--out", str(tmp_path), *flags]) == 2
    err = capsys.readouterr().err
    assert named in err and len(err.strip().splitlines()) == 1, err
    assert not any(tmp_path.iterdir())


def test_a_results_folder_that_cannot_be_written_is_named(tmp_path, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    assert main(["run", PROBE, "--only", "ok", "--out", str(blocker / "sub")]) == 2
    err = capsys.readouterr().err
    assert "argument --out: the results folder" in err and "cannot be written" in err, err
