"""Executors: failures become rows, the run goes on; Dask and local agree; seeded pairing."""
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from conftest import DATA, ROOT, child_pids
from pipeline.config import load_experiment
from pipeline.diff import not_compared
from pipeline.runner import run_experiment
from pipeline.sampling import trial_rng
from pipeline.store import load_table
from pipeline.tasks import qs_planning

# Which columns two runs of the same trials may not share: `pipeline diff`'s own rule, plus the
# final dual/primal infeasibilities, which differ in their last digits between processes.
FINAL_RESIDUALS = ("solver_final_inf_du", "solver_final_inf_pr")


def test_raise_crash_and_timeout_become_failed_rows(tmp_path):
    exp = load_experiment(DATA / "probe.yaml")
    summary = run_experiment(exp, tmp_path / "probe", trials=2, workers=2, quiet=True)
    df = load_table(tmp_path / "probe")
    assert summary.computed == 8 and len(df) == 8
    by = {c: d for c, d in df.groupby("condition")}
    assert by["ok"].success.all() and (by["ok"].status == "ok").all()
    assert (by["raises"].status == "error").all()
    assert by["raises"].failure_reason.str.contains("probe raised on purpose").all()
    assert by["raises"].solver_log.str.contains("Traceback").all()
    assert (by["crashes"].status == "crashed").all()
    assert by["crashes"].failure_reason.str.contains("SIGSEGV").all()
    assert (by["hangs"].status == "timeout").all()
    assert by["hangs"].failure_reason.str.contains("time limit of 2.0 s").all()
    assert not df.loc[df.condition != "ok", "success"].any()


def test_killed_run_leaves_no_trial_running(tmp_path):
    # regression: a run killed by a signal left its sandbox children computing their trials
    variant = tmp_path / "probe_long.yaml"
    variant.write_text(f"extends: {DATA / 'probe.yaml'}\nname: probe_long\ntime_limit_s: 120\n")
    script = (f"from pipeline.config import load_experiment\n"
              f"from pipeline.runner import run_experiment\n"
              f"exp = load_experiment({str(variant)!r})\n"
              f"run_experiment(exp, {str(tmp_path)!r}, only='hangs', trials=1, quiet=True)\n")
    parent = subprocess.Popen([sys.executable, "-c", script], cwd=ROOT)
    deadline = time.monotonic() + 30
    while not (kids := child_pids(parent.pid)) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert kids, "the run started no sandbox"
    parent.kill()
    parent.wait()
    deadline = time.monotonic() + 5
    while any(Path(f"/proc/{k}").exists() and "Z" not in _state(k) for k in kids) \
            and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not [k for k in kids if Path(f"/proc/{k}").exists() and "Z" not in _state(k)]


def _state(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return "Z"


def test_seeded_pairing_same_sample_for_every_condition_and_alone():
    exp = load_experiment(DATA / "qs_small.yaml")
    task = exp.conditions[0].task
    a = [qs_planning.sample(task, trial_rng(exp.seed, i)) for i in range(5)]
    b = [qs_planning.sample(exp.conditions[1].task, trial_rng(exp.seed, i)) for i in range(5)]
    assert a == b
    assert qs_planning.sample(task, trial_rng(exp.seed, 3)) == a[3]  # trial 3 alone
    assert len({s["goal_x"] for s in a}) == 5


def test_single_trial_run_matches_full_run(tmp_path):
    exp = load_experiment(DATA / "qs_small.yaml")
    run_experiment(exp, tmp_path / "full", only="stc_*", quiet=True)
    run_experiment(exp, tmp_path / "one", only="stc_*", trial=1, quiet=True)
    full = load_table(tmp_path / "full").set_index("trial")
    one = load_table(tmp_path / "one").set_index("trial")
    assert list(one.index) == [1]
    for col in ("goal_x", "goal_y", "goal_theta", "objective", "final_position_error_m"):
        assert one.loc[1, col] == pytest.approx(full.loc[1, col], rel=1e-9)


@pytest.mark.slow  # real time or a long run: make test-slow
def test_dask_and_local_give_same_rows(tmp_path):
    exp = load_experiment(DATA / "qs_small.yaml")
    run_experiment(exp, tmp_path / "local", workers=2, quiet=True)
    run_experiment(exp, tmp_path / "dask", workers=2, executor="dask", quiet=True)
    a = load_table(tmp_path / "local")
    b = load_table(tmp_path / "dask")
    assert set(a.executor) == {"local"} and set(b.executor) == {"dask"}
    assert b.worker.str.startswith("dask-tcp://").all()
    assert a.worker.str.startswith("local-").all()
    cols = [c for c in a.columns if not (not_compared(c) or c in FINAL_RESIDUALS)]
    pd.testing.assert_frame_equal(a[cols].reset_index(drop=True), b[cols].reset_index(drop=True),
                                  check_exact=False, rtol=1e-9)
    assert np.all(a.success.to_numpy() == b.success.to_numpy())


def test_a_slow_starting_trial_process_does_not_eat_the_trials_time_limit(tmp_path, monkeypatch):
    """A child that takes 3 s to start (a loaded machine importing the project) still runs a
    0.2 s trial within its 2 s limit: the clock starts when the child is ready."""
    from pipeline.sandbox import Sandbox
    slow = [sys.executable, "-c", "import runpy, time; time.sleep(3); "
                                  "runpy.run_module('pipeline.sandbox_child', run_name='__main__')"]
    monkeypatch.setattr(Sandbox, "_command", lambda self: slow)
    exp = load_experiment(DATA / "probe.yaml")
    run_experiment(exp, tmp_path / "probe", trials=1, workers=1, only="ok", quiet=True)
    row = load_table(tmp_path / "probe").iloc[0]
    assert row.status == "ok" and row.success, row.failure_reason


def _probe_with(tmp_path: Path, behaviour: str, sleep_s: float = 0.0) -> Path:
    path = tmp_path / "machine.yaml"
    path.write_text((DATA / "probe.yaml").read_text().split("conditions:")[0] +
                    f"conditions:\n  - name: it\n    formulation: {{kind: probe, behaviour: "
                    f"{behaviour}, sleep_s: {sleep_s}}}\n")
    return path


def test_a_trial_killed_from_outside_is_stored_for_a_retry_and_counted_apart(tmp_path):
    exp = load_experiment(_probe_with(tmp_path, "killed"))
    out = tmp_path / "machine"
    run_experiment(exp, out, trials=1, quiet=True)
    row = load_table(out).iloc[0]
    assert row.status == "machine" and "killed by SIGKILL from outside the trial" in \
        row.failure_reason
    assert run_experiment(exp, out, trials=1, quiet=True).computed == 1   # retried, not cached
    from pipeline.report import condition_table
    table = condition_table(load_table(out), exp)
    assert table.retried.iloc[0] == 1 and table.trials.iloc[0] == 0


def test_a_starved_trial_cut_by_its_time_limit_is_the_machines_and_other_failures_stand(
        tmp_path):
    """Asleep, a trial is on a CPU for ~0% of its wall time: compute-bound and cut by its time
    limit, it is the machine's doing; a failure no clock decided (a check that fails however
    slow the machine) and a segfault stay results (regression: on a loaded machine, failed
    checks were once retried as starved)."""
    from dataclasses import replace
    from pipeline.runner import build_specs
    from pipeline.sandbox import Sandbox
    box = Sandbox("local", "test")
    try:
        hangs = load_experiment(_probe_with(tmp_path, "hang"))
        spec = replace(build_specs(hangs, hangs.conditions, [0], tmp_path)[0], time_limit_s=1.0)
        assert box.run(spec)["status"] == "timeout"              # not compute-bound
        row = box.run(replace(spec, compute_bound=True))
        assert row["status"] == "machine" and "starved" in row["failure_reason"]
        fails = load_experiment(_probe_with(tmp_path, "fail", sleep_s=0.5))
        spec = build_specs(fails, fails.conditions, [0], tmp_path)[0]
        assert box.run(replace(spec, compute_bound=True))["status"] == "failed"
        crash = load_experiment(DATA / "probe.yaml")
        spec = build_specs(crash, [crash.condition("crashes")], [0], tmp_path)[0]
        assert box.run(replace(spec, compute_bound=True))["status"] == "crashed"
    finally:
        box.close()


def test_every_compute_bound_row_records_the_cpu_share_its_times_were_measured_at(tmp_path):
    """Asleep for its whole trial, a compute-bound trial that succeeds keeps its outcome and
    says it ran starved (cpu_share near 0); one that computes says near 1."""
    from dataclasses import replace
    from pipeline.runner import build_specs
    from pipeline.sandbox import Sandbox
    box = Sandbox("local", "test")
    try:
        sleeps = load_experiment(_probe_with(tmp_path, "ok", sleep_s=0.5))
        spec = replace(build_specs(sleeps, sleeps.conditions, [0], tmp_path)[0],
                       compute_bound=True)
        row = box.run(spec)
        assert row["success"] and row["status"] != "machine" and row["cpu_share"] < 0.2
        assert box.run(replace(spec, compute_bound=False))["cpu_share"] is None
    finally:
        box.close()


def test_a_row_whose_files_changed_or_vanished_is_recomputed(tmp_path):
    exp = load_experiment(DATA / "probe.yaml")
    out = tmp_path / "probe"
    run_experiment(exp, out, only="ok", trials=2, quiet=True)
    files = sorted((out / "trajectories").glob("*.npz"))
    assert len(files) == 2
    assert run_experiment(exp, out, only="ok", trials=2, quiet=True).computed == 0
    files[0].unlink()
    files[1].write_bytes(files[1].read_bytes() + b"\0")
    assert run_experiment(exp, out, only="ok", trials=2, quiet=True).computed == 2
    assert run_experiment(exp, out, only="ok", trials=2, quiet=True).computed == 0
