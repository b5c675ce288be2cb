"""The stage's estimator and controller run offline on a trial's MCAP log (hardware.mcap_log):

    python -m pipeline replay EXPERIMENT.yaml CONDITION TRIAL.mcap

The log's received messages are delivered as the live stage polled them, each control step
runs at its logged time with the clock reading, when its command goes out, the logged
command's stamp; the replayed commands are compared with the logged ones. Solves run without
the live time limit, so the replay matches up to the first step whose live solve ran out of
time (its logged status says so): after it the warm starts part.
"""
from __future__ import annotations

from collections import deque
from pathlib import Path
from typing import Callable

import numpy as np

from hardware.mcap_log import STEP, read
from hardware.messages import planar, seconds, velocity

TIME_LIMITED = ("Maximum_WallTime_Exceeded", "Maximum_CpuTime_Exceeded")


class ReplayClock:
    """The rig clock of a replay: `now()` returns the logged readings in turn."""

    def __init__(self, scale: float):
        self.scale = scale
        self.readings: deque[float] = deque()

    def now(self) -> float:
        return self.readings.popleft()

    def host_duration(self, rig_s: float) -> float:
        return rig_s / self.scale


class ReplayLink:
    """RigLink's state fed from a log; what the stage sends is kept."""

    def __init__(self):
        self.block = self.pusher = None
        self.rig_state, self.rig_reason = "unknown", ""
        self.sent: list[np.ndarray] = []

    def deliver(self, topic: str, msg) -> None:
        if topic == "block_pose":
            self.block = planar(msg)
        elif topic == "pusher_pose":
            stamp, pose = planar(msg)
            self.pusher = (stamp, pose[:2])
        elif topic == "rig_status":
            self.rig_state, self.rig_reason = msg.state, msg.stop_reason

    def send(self, t: float, v: np.ndarray) -> None:
        self.sent.append(np.asarray(v, float))

    def record_step(self, *args) -> None:
        pass


def replay(log: Path, make_stage: Callable, scale: float) -> list[dict]:
    """Per control step that sent a command: the logged and the replayed command (m/s),
    whether the live solve was time-limited, and the replayed step's solver iterations (None
    on a step that did not solve). `make_stage(link, clock)` builds the stage as the trial did,
    its solves unlimited."""
    messages = list(read(log))
    steps = [i for i, (topic, _, _) in enumerate(messages) if topic == STEP]
    link, clock = ReplayLink(), ReplayClock(scale)
    stage = make_stage(link, clock)
    out = []
    delivered = 0
    for j, i in enumerate(steps):
        record = messages[i][2]
        end = steps[j + 1] if j + 1 < len(steps) else len(messages)
        for topic, t, msg in messages[delivered:i]:
            if topic != "pusher_command" and topic != STEP:
                link.deliver(topic, msg)
        delivered = i
        sent = [msg for topic, _, msg in messages[i:end] if topic == "pusher_command"]
        # the command after the step's record is the step's own; the stop's hold sends too
        if sent:
            clock.readings.append(seconds(sent[0].header.stamp))
        stage.start = record["start"]
        before, rows = len(link.sent), len(stage.log.steps["t"])
        stage.step(record["now"], record["boundary"])
        if sent and len(link.sent) > before:
            solved = len(stage.log.steps["t"]) > rows and stage.log.steps["solved"][-1]
            out.append({"logged": velocity(sent[0])[1], "replayed": link.sent[-1],
                        "time_limited": any(s in record["status"] for s in TIME_LIMITED),
                        "phase": record["phase"],
                        "iterations": stage.log.steps["iterations"][-1] if solved else None})
    return out
