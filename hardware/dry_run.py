"""A dry run against a rig: connect, read its poses and status, send only zero commands, and
measure what a trial will see.

    python -m hardware.dry_run EXPERIMENT.yaml [--seconds 5] [--rig sim|dds]

Per topic: messages, rate (Hz, over their stamps), age on arrival (rig clock minus stamp: the
latency plus the offset between the rig's clock and this host's reading of it; mean, p99 and
the smallest, which bounds the offset), and the rig's heartbeats missed. With `--rig sim` it
starts the simulated rig as a trial would.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

from hardware.bus import Bus
from hardware.clock import RigClock
from hardware.messages import seconds
from hardware.stage import RigLink


class ArrivalLog:
    """Collects (arrival, stamp) per topic: RigLink's log for a dry run."""

    def __init__(self):
        self.arrivals: dict[str, list[tuple[float, float]]] = {}
        self.heartbeats: list[int] = []

    def write(self, topic: str, msg, log_time_s: float) -> None:
        self.arrivals.setdefault(topic, []).append((log_time_s, seconds(msg.header.stamp)))
        if topic == "rig_status":
            self.heartbeats.append(int(msg.heartbeat))

    def write_step(self, record: dict, log_time_s: float) -> None:
        pass


def dry_run(link: RigLink, clock: RigClock, seconds: float, period_s: float) -> dict:
    """Poll and send zero commands every `period_s` for `seconds` (rig clock); the figures."""
    log = link.log
    end = clock.now() + seconds
    t = clock.now()
    while t < end:
        link.poll()
        link.send(clock.now(), np.zeros(2))
        t += period_s
        clock.sleep_until(t)
    link.poll()
    out: dict = {}
    for topic, pairs in sorted(log.arrivals.items()):
        if topic in ("pusher_command", "stage_status"):
            continue
        arrival, stamp = np.array(pairs).T
        age = arrival - stamp
        span = np.ptp(stamp)
        out[topic] = {"messages": len(pairs),
                      "rate_hz": (len(pairs) - 1) / span if span > 0 else float("nan"),
                      "age_mean_s": float(age.mean()), "age_p99_s": float(np.percentile(age, 99)),
                      "age_min_s": float(age.min())}
    beats = np.diff(log.heartbeats) if len(log.heartbeats) > 1 else np.ones(0)
    out["rig_status"] = {**out.get("rig_status", {}),
                         "heartbeats_missed": int(np.sum(np.maximum(beats - 1, 0))),
                         "state": link.rig_state}
    return out


def main(argv: list[str] | None = None) -> int:
    from pipeline.config import load_experiment
    from pipeline.tasks.hw_pushing import _start_rig
    ap = argparse.ArgumentParser(prog="python -m hardware.dry_run", description=__doc__.split("\n")[0])
    ap.add_argument("experiment", type=Path)
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--rig", choices=["sim", "dds"])
    args = ap.parse_args(argv)
    exp = load_experiment(args.experiment, {"rig": {"kind": args.rig}} if args.rig else None)
    task = exp.conditions[0].task
    clock = RigClock(task.rig.time_scale)
    proc, namespace, loopback = None, task.rig.namespace, task.rig.dds.loopback
    with tempfile.TemporaryDirectory(prefix="stc_cip_dry_") as tmp:
        if task.rig.kind == "sim":
            proc, setup = _start_rig(task, clock, Path(tmp), args.seconds + 10.0)
            namespace, loopback = setup["namespace"], True
        try:
            link = RigLink(Bus(task.rig.domain, namespace, loopback), clock, ArrivalLog())
            figures = dry_run(link, clock, args.seconds, task.stage.period_s)
        finally:
            if proc is not None:
                proc.terminate()
                proc.wait(timeout=30)
    for topic, f in figures.items():
        print(f"{topic}: " + ", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}"
                                       for k, v in f.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
