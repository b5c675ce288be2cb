"""Executors: run TrialSpecs and hand back rows as they finish.

- `local`: one thread per worker in this process, each owning a Sandbox child process
  (one thread per solve: OMP/OPENBLAS/MKL threads set to 1 in the children). On Ctrl-C it
  starts no more trials and hands back the rows of those under way before it re-raises.
- `dask`: Dask distributed; a LocalCluster by default or an existing cluster at `address`.
  Each Dask worker process keeps its own Sandbox, so time limits and crash isolation are the
  same as locally, and rows name the Dask worker that ran them.
"""
from __future__ import annotations

import os
import queue
import threading
import time
from typing import Iterator

from pipeline.sandbox import Sandbox
from pipeline.trial import TrialSpec

INTERRUPT_GRACE_S = 10.0  # how long a Ctrl-C'd run waits for the rows of its running trials


def default_workers() -> int:
    return max(1, len(os.sched_getaffinity(0)))


def run_local(specs: list[TrialSpec], workers: int) -> Iterator[dict]:
    """Rows of `specs` in completion order, computed by `workers` sandboxes."""
    todo: queue.Queue = queue.Queue()
    for s in specs:
        todo.put(s)
    done: queue.Queue = queue.Queue()
    stop = threading.Event()

    def work(i: int) -> None:
        box = Sandbox("local", f"local-{i}")
        try:
            while not stop.is_set():
                try:
                    spec = todo.get_nowait()
                except queue.Empty:
                    return
                done.put(box.run(spec))
        finally:
            box.close()
            done.put(None)

    threads = [threading.Thread(target=work, args=(i,), daemon=True)
               for i in range(max(1, min(workers, len(specs))))]
    for t in threads:
        t.start()
    finished = 0
    try:
        while finished < len(threads):
            row = done.get()
            if row is None:
                finished += 1
            else:
                yield row
    except KeyboardInterrupt:
        # Ctrl-C reached the trials' processes too: each replies at once with its row (a
        # hardware trial once its stage has stopped the rig); those rows are kept
        stop.set()
        deadline = time.monotonic() + INTERRUPT_GRACE_S
        while finished < len(threads) and (left := deadline - time.monotonic()) > 0:
            try:
                row = done.get(timeout=left)
            except queue.Empty:
                break
            if row is None:
                finished += 1
            else:
                yield row
        raise
    finally:
        stop.set()
        for t in threads:
            t.join(timeout=5)


_DASK_SANDBOX: Sandbox | None = None


def _run_in_dask_worker(spec: TrialSpec) -> dict:
    """Runs inside a Dask worker: the worker's own sandbox runs the trial."""
    global _DASK_SANDBOX
    from distributed import get_worker
    if _DASK_SANDBOX is None:
        _DASK_SANDBOX = Sandbox("dask", f"dask-{get_worker().address}")
    return _DASK_SANDBOX.run(spec)


def run_dask(specs: list[TrialSpec], workers: int, address: str | None) -> Iterator[dict]:
    """Rows of `specs` in completion order, computed on a Dask cluster."""
    from distributed import Client, LocalCluster, as_completed
    cluster = None
    if address is None:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    else:
        client = Client(address)
    try:
        futures = client.map(_run_in_dask_worker, specs, pure=False)
        for fut in as_completed(futures):
            yield fut.result()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
