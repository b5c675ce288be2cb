"""A dry run against a rig: connect, read its poses and status, send only zero commands, and
measure what a trial will see.

    python -m pipeline dry-run EXPERIMENT.yaml [--seconds 5] [--rig sim|dds]

Per topic: messages, rate (Hz, over their stamps), age on arrival (rig clock minus stamp: the
latency plus the offset between the rig's clock and this host's reading of it; mean, p99 and
the smallest, which bounds the offset), and the rig's heartbeats missed. With `--rig sim` it
starts the simulated rig as a trial would.
"""
from __future__ import annotations

import numpy as np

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
