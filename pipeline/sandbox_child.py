"""The sandbox's child process (pipeline.sandbox): it watches its parent before it imports
anything heavy, so a run killed while its child is still importing (a loaded machine) takes the
child with it within half a second; then it runs the trials it is sent, one at a time.

Run as `python -m pipeline.sandbox_child` by pipeline.sandbox.Sandbox.
"""
from __future__ import annotations

import ctypes
import os
import sys
import threading
import time
import traceback

from pipeline.framing import recv, send

PARENT_VAR = "STC_CIP_SANDBOX_PARENT"  # the pid the child must outlive no longer than 0.5 s


def _exit_with_parent(parent: int, poll_s: float = 0.5) -> None:
    """End this process once its parent is gone (killed runs must not leave trials running)."""
    while os.getppid() == parent:
        time.sleep(poll_s)
    os._exit(1)


def _serve() -> None:
    """Child loop: watch the parent, import the project, then read (spec, log path,
    executor, worker), run, reply."""
    # the parent's pid as it started us: it may already be gone by the time we get here
    parent = int(os.environ.get(PARENT_VAR, os.getppid()))
    threading.Thread(target=_exit_with_parent, args=(parent,), daemon=True).start()
    from pipeline.trial import run_trial
    libc = ctypes.CDLL(None)
    reply_fd = os.dup(1)
    os.dup2(2, 1)  # nothing printed outside a trial may reach the reply channel
    request_fd = sys.stdin.fileno()
    saved_out, saved_err = os.dup(1), os.dup(2)
    send(reply_fd, ("ready", None))
    while True:
        try:
            msg = recv(request_fd)
        except KeyboardInterrupt:  # Ctrl-C between trials: the parent handles it
            return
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
            except KeyboardInterrupt:  # Ctrl-C: the trial's row says so, the run resumes it
                reply = ("interrupted", traceback.format_exc())
            finally:
                sys.stdout.flush()
                sys.stderr.flush()
                libc.fflush(None)  # C-level buffers of solvers that print through stdio
                os.dup2(saved_out, 1)
                os.dup2(saved_err, 2)
        send(reply_fd, reply)


if __name__ == "__main__":
    _serve()
