"""A long-lived child process that runs trials in isolation, with a hard time limit.

The parent (a thread of the local executor, or a Dask task) sends a TrialSpec; the child
redirects its stdout/stderr (where solvers print) to the trial's log file, runs the trial and
sends the row back. A trial that raises becomes a failed row with the traceback; one whose
child dies (segfault, kill) or runs past its limit becomes a failed row with the reason and
the log so far, and the child is replaced for the next trial. A failure the machine caused
(the child killed by a signal from outside, or a compute-bound trial cut by a wall-clock limit
with less than half its wall time on a CPU) is stored with status `machine`, which the next
run retries. A new child says when it has
imported the project; the trial's clock starts after that, so start-up on a loaded machine
does not eat a trial's time limit. A child whose parent dies
(the run killed with SIGKILL or SIGTERM) ends within half a second, mid-trial.

The child runs `python -m pipeline.sandbox_child`; requests arrive on its stdin, replies
leave on its original stdout, both length-prefixed pickles (pipeline.framing).
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from pipeline.framing import recv, send
from pipeline.sandbox_child import PARENT_VAR
from pipeline.statuses import INTERRUPTED, MACHINE, MIN_CPU_SHARE, cut_by_wall_clock
from pipeline.trial import TrialSpec, failed_row

EXTERNAL_SIGNALS = (signal.SIGKILL, signal.SIGTERM, signal.SIGINT, signal.SIGHUP)
THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
               "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")
LOG_TAIL_CHARS = 4000
STARTUP_LIMIT_S = 300.0  # a child that has not imported the project by then is broken


def log_tail(path: Path) -> str:
    try:
        text = path.read_text(errors="replace")
    except OSError:
        return ""
    return text[-LOG_TAIL_CHARS:]


def cpu_seconds(pid: int) -> float | None:
    """The user and system CPU time (s) a process and its waited-for children (a compiler
    it ran) have had, from /proc (None elsewhere)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except (OSError, IndexError):
        return None
    return sum(int(f) for f in fields[11:15]) / os.sysconf("SC_CLK_TCK")


def machine_cause(spec: TrialSpec, row: dict, code: int | None,
                  cpu_share: float | None) -> str | None:
    """Why a failed trial's row is the machine's doing rather than a result: its process
    killed by a signal from outside it (an OOM kill, a user), or a compute-bound trial cut by
    a wall-clock limit while starved of CPU; None when the row is the trial's own (a failure
    no clock decided stands, however slow the machine was; its times are marked by its
    `cpu_share`, and no reference takes a starved row: pipeline.reference)."""
    if row.get("success"):
        return None
    if row.get("status") == "crashed" and code is not None and code < 0 and \
            -code in [int(s) for s in EXTERNAL_SIGNALS]:
        return f"killed by {signal.Signals(-code).name} from outside the trial"
    if starved(spec, cpu_share) and cut_by_wall_clock(row):
        return (f"starved: its process was on a CPU for {cpu_share:.0%} of its wall time "
                f"(a compute-bound trial below {MIN_CPU_SHARE:.0%})")
    return None


def starved(spec: TrialSpec, cpu_share: float | None) -> bool:
    """A compute-bound trial on a CPU for less than MIN_CPU_SHARE of its wall time."""
    return spec.compute_bound and cpu_share is not None and cpu_share < MIN_CPU_SHARE


def _as_machine(row: dict, cause: str | None) -> dict:
    """The row marked as the machine's (status MACHINE, the cause before its own reason)."""
    if cause is not None:
        row.update(status=MACHINE, failure_reason=f"{cause}; retried by the next run ("
                                                  f"{row.get('failure_reason') or 'no reason'})")
    return row


class Sandbox:
    """One child process; `run(spec)` returns the trial's row whatever happens to the child."""

    def __init__(self, executor: str, worker_label: str):
        self.executor = executor
        self.worker_label = worker_label
        self.proc: subprocess.Popen | None = None

    def _command(self) -> list[str]:
        return [sys.executable, "-m", "pipeline.sandbox_child"]

    def _start(self) -> str | None:
        """Start the child and wait until it has imported what trials need (its start-up is
        not the trial's time); None when ready, else why it is not."""
        env = dict(os.environ, **{v: "1" for v in THREAD_VARS})
        root = str(Path(__file__).resolve().parent.parent)
        env["PYTHONPATH"] = root + os.pathsep + env.get("PYTHONPATH", "")
        env[PARENT_VAR] = str(os.getpid())
        self.proc = subprocess.Popen(self._command(), cwd=root, stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, env=env)
        try:
            reply = recv(self.proc.stdout.fileno(), deadline=time.monotonic() + STARTUP_LIMIT_S)
        except TimeoutError:
            reply = None
        if reply == ("ready", None):
            return None
        self.close()
        return f"the trial's process did not start within {STARTUP_LIMIT_S} s"

    def close(self) -> None:
        if self.proc is not None:
            self.proc.kill()
            self.proc.wait()
            self.proc = None

    def run(self, spec: TrialSpec) -> dict:
        log = Path(spec.out_dir) / "logs" / f"{spec.condition_name}__trial{spec.trial:04d}.log"
        log.parent.mkdir(parents=True, exist_ok=True)
        if self.proc is None or self.proc.poll() is not None:
            why = self._start()
            if why is not None:
                return failed_row(spec, self.executor, self.worker_label, "crashed", why, 0.0, "")
        worker = f"{self.worker_label}/pid{self.proc.pid}"
        pid = self.proc.pid
        t0, cpu0 = time.monotonic(), cpu_seconds(pid)

        def cpu_share() -> float | None:
            cpu1, wall = cpu_seconds(pid), time.monotonic() - t0
            return None if cpu0 is None or cpu1 is None or wall <= 0 else (cpu1 - cpu0) / wall

        send(self.proc.stdin.fileno(), (spec, str(log), self.executor, worker))
        try:
            reply = recv(self.proc.stdout.fileno(), deadline=t0 + spec.time_limit_s)
        except TimeoutError:
            share = cpu_share()
            self.close()
            row = failed_row(spec, self.executor, worker, "timeout",
                             f"ran past its time limit of {spec.time_limit_s} s and was killed",
                             time.monotonic() - t0, log_tail(log))
            return _as_machine(row, machine_cause(spec, row, None, share))
        if reply is None:
            code = self.proc.wait()
            self.proc = None
            why = f"signal {signal.Signals(-code).name}" if code < 0 else f"exit code {code}"
            row = failed_row(spec, self.executor, worker, "crashed",
                             f"the trial's process died ({why})", time.monotonic() - t0,
                             log_tail(log))
            return _as_machine(row, machine_cause(spec, row, code, None))
        kind, payload = reply
        share = cpu_share()
        if kind == "interrupted":
            return failed_row(spec, self.executor, worker, INTERRUPTED,
                              f"interrupted (Ctrl-C) after {time.monotonic() - t0:.1f} s; the "
                              "next run recomputes it", time.monotonic() - t0,
                              log_tail(log) + "\n" + payload)
        if kind == "ok":
            payload["cpu_share"] = share if spec.compute_bound else None
            return _as_machine(payload, machine_cause(spec, payload, None, share))
        row = failed_row(spec, self.executor, worker, "error", payload.strip().splitlines()[-1],
                         time.monotonic() - t0, log_tail(log) + "\n" + payload)
        return _as_machine(row, machine_cause(spec, row, None, share))
