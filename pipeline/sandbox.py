"""A long-lived child process that runs trials in isolation, with a hard time limit.

The parent (a thread of the local executor, or a Dask task) sends a TrialSpec; the child
redirects its stdout/stderr (where solvers print) to the trial's log file, runs the trial and
sends the row back. A trial that raises becomes a failed row with the traceback; one whose
child dies (segfault, kill) or runs past its limit becomes a failed row with the reason and
the log so far, and the child is replaced for the next trial. A new child says when it has
imported the project; the trial's clock starts after that, so start-up on a loaded machine
does not eat a trial's time limit. A child whose parent dies
(the run killed with SIGKILL or SIGTERM) ends within half a second, mid-trial.

Run as `python -m pipeline.sandbox`: requests arrive on stdin, replies leave on the original
stdout; both are length-prefixed pickles.
"""
from __future__ import annotations

import os
import pickle
import selectors
import signal
import struct
import subprocess
import sys
import time
import traceback
from pathlib import Path

from pipeline.trial import TrialSpec, failed_row

THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
               "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")
LOG_TAIL_CHARS = 4000
PARENT_VAR = "STC_CIP_SANDBOX_PARENT"  # the pid the child must outlive no longer than 0.5 s
STARTUP_LIMIT_S = 300.0  # a child that has not imported the project by then is broken


def _send(fd: int, obj) -> None:
    data = pickle.dumps(obj)
    os.write(fd, struct.pack("!Q", len(data)))
    view = memoryview(data)
    while view:
        n = os.write(fd, view)
        view = view[n:]


def _read_exact(fd: int, n: int, deadline: float | None) -> bytes | None:
    """n bytes from fd, or None on EOF; raises TimeoutError past `deadline`."""
    buf = bytearray()
    sel = selectors.DefaultSelector()
    sel.register(fd, selectors.EVENT_READ)
    try:
        while len(buf) < n:
            timeout = None if deadline is None else max(deadline - time.monotonic(), 0.0)
            if not sel.select(timeout):
                raise TimeoutError
            chunk = os.read(fd, n - len(buf))
            if not chunk:
                return None
            buf += chunk
    finally:
        sel.close()
    return bytes(buf)


def _recv(fd: int, deadline: float | None = None):
    head = _read_exact(fd, 8, deadline)
    if head is None:
        return None
    body = _read_exact(fd, struct.unpack("!Q", head)[0], deadline)
    return None if body is None else pickle.loads(body)


def log_tail(path: Path) -> str:
    try:
        text = path.read_text(errors="replace")
    except OSError:
        return ""
    return text[-LOG_TAIL_CHARS:]


class Sandbox:
    """One child process; `run(spec)` returns the trial's row whatever happens to the child."""

    def __init__(self, executor: str, worker_label: str):
        self.executor = executor
        self.worker_label = worker_label
        self.proc: subprocess.Popen | None = None

    def _command(self) -> list[str]:
        return [sys.executable, "-m", "pipeline.sandbox"]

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
            reply = _recv(self.proc.stdout.fileno(), deadline=time.monotonic() + STARTUP_LIMIT_S)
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
        t0 = time.monotonic()
        _send(self.proc.stdin.fileno(), (spec, str(log), self.executor, worker))
        try:
            reply = _recv(self.proc.stdout.fileno(), deadline=t0 + spec.time_limit_s)
        except TimeoutError:
            self.close()
            return failed_row(spec, self.executor, worker, "timeout",
                              f"ran past its time limit of {spec.time_limit_s} s and was killed",
                              time.monotonic() - t0, log_tail(log))
        if reply is None:
            code = self.proc.wait()
            self.proc = None
            why = f"signal {signal.Signals(-code).name}" if code < 0 else f"exit code {code}"
            return failed_row(spec, self.executor, worker, "crashed",
                              f"the trial's process died ({why})", time.monotonic() - t0,
                              log_tail(log))
        kind, payload = reply
        if kind == "ok":
            return payload
        return failed_row(spec, self.executor, worker, "error", payload.strip().splitlines()[-1],
                          time.monotonic() - t0, log_tail(log) + "\n" + payload)


def _exit_with_parent(parent: int, poll_s: float = 0.5) -> None:
    """End this process once its parent is gone (killed runs must not leave trials running)."""
    while os.getppid() == parent:
        time.sleep(poll_s)
    os._exit(1)


def _serve() -> None:
    """Child loop: read (spec, log path, executor, worker), run, reply."""
    import ctypes
    import threading

    from pipeline.trial import run_trial
    # the parent's pid as it started us: it may already be gone by the time we get here
    parent = int(os.environ.get(PARENT_VAR, os.getppid()))
    threading.Thread(target=_exit_with_parent, args=(parent,), daemon=True).start()
    libc = ctypes.CDLL(None)
    reply_fd = os.dup(1)
    os.dup2(2, 1)  # nothing printed outside a trial may reach the reply channel
    request_fd = sys.stdin.fileno()
    saved_out, saved_err = os.dup(1), os.dup(2)
    _send(reply_fd, ("ready", None))
    while True:
        msg = _recv(request_fd)
        if msg is None:
            return
        spec, log_path, executor, worker = msg
        with open(log_path, "w") as logf:
            sys.stdout.flush()
            sys.stderr.flush()
            os.dup2(logf.fileno(), 1)
            os.dup2(logf.fileno(), 2)
            try:
                row = run_trial(spec, executor)
                row["worker"] = worker
                reply = ("ok", row)
            except Exception:  # the trial's own failure: reported as a row, the loop goes on
                reply = ("error", traceback.format_exc())
            finally:
                sys.stdout.flush()
                sys.stderr.flush()
                libc.fflush(None)  # C-level buffers of solvers that print through stdio
                os.dup2(saved_out, 1)
                os.dup2(saved_err, 2)
        _send(reply_fd, reply)


if __name__ == "__main__":
    _serve()
