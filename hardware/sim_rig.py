"""The simulated rig: its own process, its own clock, the rig protocol on DDS (hardware.bus).

    python -m hardware.sim_rig --setup SETUP.json

SETUP.json holds `profile` (a RigProfile), `block_start` [x, y, theta] (m, m, rad),
`pusher_start` [x, y] (m), `domain`, `namespace`, `origin` (the clock's origin, host seconds),
`duration_s` (rig seconds after which it exits) and `token`, the arming token of the stage
that started it: a command without it (a stray publisher, a replayed log, a second run)
neither moves the rig nor feeds its watchdog, and is counted (`foreign_commands` in the
truth file). Every `tick_s` of its clock it takes the
commands that arrived (each at the tick of its stamp), applies the watchdog, moves the pusher's
drive (PusherDrive) towards the command and steps MuJoCo (plants.mujoco_pusher, the block on its
support grid) over the tick; it applies the scripted pushes when due (their times count from
the first stage status saying 'track', as an operator pushes once the trial runs); it captures
the block's pose at the tracker's rate with noise and drops and publishes it after the
tracker's latency, the pusher's pose likewise, and its status at STATUS_RATE_HZ. Only the rig
knows the true pose: it writes it, with every push applied, to `truth` (a .npz) at exit for
the recorder, never to the bus.

States: 'idle' (no command received yet, the pusher held still), 'active', 'stopped' (latched:
the watchdog saw no command for `watchdog_s`, SIGTERM/SIGINT arrived, or the process that
started the rig is gone; the pusher brought to rest at the drive's acceleration limit and held
there whatever arrives after; the process then exits).
"""
from __future__ import annotations

import argparse
import heapq
import itertools
import json
import math
import os
import signal
import sys
import threading
import time
from pathlib import Path

import numpy as np

from hardware.bus import STATUS_RATE_HZ, Bus, take
from hardware.clock import RigClock
from hardware.messages import command_token, planar_pose, status, velocity
from hardware.rig_profile import PusherDrive, RigProfile
from hardware.safety import clip_norm
from plants.mujoco_pusher import MujocoPushingPlant


STAMP_RESOLUTION_S = 1e-6  # a stamp less the clock's start, both near 1.7e9 s: 0.2 us apart


class DriveState:
    """The pusher's velocity (m/s, world frame) under PusherDrive's first-order response."""

    def __init__(self, drive: PusherDrive):
        self.drive = drive
        self.v = np.zeros(2)

    def update(self, target: np.ndarray, dt: float) -> np.ndarray:
        d = self.drive
        target = clip_norm(np.asarray(target, float), d.speed_max_mps)
        change = (target - self.v) * (1.0 - math.exp(-dt / d.time_constant_s))
        self.v = clip_norm(self.v + clip_norm(change, d.accel_max_mps2 * dt), d.speed_max_mps)
        return self.v


class SimulatedRig:
    """One trial's rig (see the module docstring)."""

    def __init__(self, setup: dict):
        self.profile = RigProfile.model_validate(setup["profile"])
        p = self.profile
        self.clock = RigClock(p.time_scale, setup.get("origin"))
        self.t0 = self.clock.now()  # again when the loop starts: the set-up takes a while
        self.duration_s = float(setup["duration_s"])
        self.truth_path = setup.get("truth")
        start = np.asarray(setup["block_start"], float)
        self.plant = MujocoPushingPlant(p.block, p.physics, np.r_[start, 0.0])
        self.plant.place_pusher(np.asarray(setup["pusher_start"], float))
        self.drive = DriveState(p.pusher)
        self.rng = np.random.default_rng(p.seed)
        bus = Bus(int(setup["domain"]), setup["namespace"], loopback=setup.get("loopback", True))
        self.block_out, self.pusher_out = bus.writer("block_pose"), bus.writer("pusher_pose")
        self.status_out, self.commands = bus.writer("rig_status"), bus.reader("pusher_command")
        self.stage_states = bus.reader("stage_status")
        self.track_start: float | None = None  # when the stage said it began tracking
        self.state, self.stop_reason = "idle", ""
        self.command, self.last_command_t = np.zeros(2), -math.inf
        self.token = str(setup.get("token", ""))  # the arming stage's: other commands dropped
        self.foreign = 0  # commands dropped for lacking the token
        self.lag_max = 0.0  # how far (rig s) the loop fell behind its clock at worst
        self.heartbeat = 0
        self.pushes = sorted(p.pushes, key=lambda e: e.time_s)
        self.outbox: list[tuple[float, int, str, object]] = []  # (due, seq, topic, message)
        self.arrived: list[tuple[float, int, np.ndarray]] = []  # commands: (due, seq, v)
        self._seq = itertools.count()
        self.truth: dict[str, list] = {k: [] for k in ("t", "block", "pusher", "v")}
        self.applied: list[tuple[float, float, float, float, float]] = []

    def stop(self, reason: str) -> None:
        if self.state != "stopped":
            self.state, self.stop_reason = "stopped", reason

    def run(self) -> None:
        p = self.profile
        tick = p.tick_s
        self.t0 = self.clock.now()  # the first stamps are fresh however long the set-up took
        next_block, next_pusher, next_status = 0.0, 0.0, 0.0
        k = 0
        while True:
            t = k * tick  # rig seconds since the start
            if t > self.duration_s:
                self.stop("duration reached")
                self._publish_status(t)
                break
            self._read_commands(t)
            if self.state == "active" and t - self.last_command_t > p.watchdog_s:
                self.stop(f"watchdog: no command for {p.watchdog_s} s")
            target = self.command if self.state == "active" else np.zeros(2)
            v = self.drive.update(target, tick)
            if self.track_start is None and any(m.state == "track"
                                                for m in take(self.stage_states)):
                self.track_start = t
            while self.pushes and self.track_start is not None \
                    and self.pushes[0].time_s <= t - self.track_start:
                self._push(t, self.pushes.pop(0))
            self.plant.command(v)
            self.plant.advance(tick)
            t_after = t + tick
            self._log_truth(t_after, v)
            if t_after >= next_block:
                next_block += 1.0 / p.tracker.rate_hz
                self._capture_block(t_after)
            if t_after >= next_pusher:
                next_pusher += 1.0 / p.pusher.feedback_rate_hz
                self._queue(t_after + p.pusher.feedback_latency_s, "pusher",
                            planar_pose(self.t0 + t_after, *self.plant.pusher_xy(), 0.0))
            if t_after >= next_status:
                next_status += 1.0 / STATUS_RATE_HZ
                self._publish_status(t_after)
            self._send_due(t_after)
            k += 1
            self.lag_max = max(self.lag_max, self.clock.now() - (self.t0 + t_after))
            self.clock.sleep_until(self.t0 + t_after)
        self._save_truth()

    def _read_commands(self, t: float) -> None:
        """Apply the commands that have arrived by rig time `t` (s since the start): each at
        the first tick at or after its stamp, so a rig process that fell behind its clock (a
        loaded machine) and catches up tick by tick sees them when they were sent, not all at
        its first late tick followed by a silence its own watchdog would stop on."""
        for msg in take(self.commands):
            if self.token and command_token(msg) != self.token:
                self.foreign += 1  # not the arming stage's: it neither moves nor feeds the rig
                continue
            stamp, v = velocity(msg)
            due = stamp - self.t0 if math.isfinite(stamp) else t
            heapq.heappush(self.arrived, (due, next(self._seq), v))
        while self.arrived and self.arrived[0][0] <= t + STAMP_RESOLUTION_S:
            v = heapq.heappop(self.arrived)[2]
            if not np.all(np.isfinite(v)):
                self.stop("a command that is not a finite number")
                continue
            if self.state == "idle":
                self.state = "active"
            self.command, self.last_command_t = v, t

    def _push(self, t: float, push) -> None:
        d = np.asarray(push.direction, float)
        d = d / np.hypot(*d)
        x, y, theta = self.plant.block_pose()
        c, s = math.cos(theta), math.sin(theta)
        px, py = push.point_m
        point = np.array([x + c * px - s * py, y + s * px + c * py])
        self.plant.apply_impulse(point, push.impulse_ns * d)
        self.applied.append((self.t0 + t, *point, *(push.impulse_ns * d)))

    def _capture_block(self, t: float) -> None:
        tr = self.profile.tracker
        if self.rng.random() < tr.drop_rate:
            return
        x, y, theta = self.plant.block_pose()
        noise = self.rng.normal(0.0, [tr.position_noise_m, tr.position_noise_m, tr.angle_noise_rad])
        self._queue(t + tr.latency_s, "block",
                    planar_pose(self.t0 + t, x + noise[0], y + noise[1], theta + noise[2]))

    def _queue(self, due: float, topic: str, msg) -> None:
        heapq.heappush(self.outbox, (due, next(self._seq), topic, msg))

    def _send_due(self, t: float) -> None:
        while self.outbox and self.outbox[0][0] <= t + 1e-12:
            _, _, topic, msg = heapq.heappop(self.outbox)
            (self.block_out if topic == "block" else self.pusher_out).write(msg)

    def _publish_status(self, t: float) -> None:
        self.heartbeat += 1
        self.status_out.write(status(self.t0 + t, self.heartbeat, self.state, self.stop_reason,
                                     self.profile.time_scale))

    def _log_truth(self, t: float, v: np.ndarray) -> None:
        self.truth["t"].append(self.t0 + t)
        self.truth["block"].append(self.plant.block_pose())
        self.truth["pusher"].append(self.plant.pusher_xy())
        self.truth["v"].append(np.array(v))

    def _save_truth(self) -> None:
        if self.truth_path:
            np.savez(self.truth_path, **{k: np.array(v) for k, v in self.truth.items()},
                     pushes=np.array(self.applied).reshape(-1, 5),
                     stop_reason=np.array(self.stop_reason),
                     foreign_commands=np.array(self.foreign),
                     lag_max_s=np.array(self.lag_max))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m hardware.sim_rig", description=__doc__.split("\n")[0])
    ap.add_argument("--setup", required=True, type=Path, help="the trial's setup (JSON)")
    args = ap.parse_args(argv)
    rig = SimulatedRig(json.loads(args.setup.read_text()))

    def end(reason: str) -> None:
        rig.stop(reason)
        rig.duration_s = 0.0  # the loop publishes the stop and exits
    signal.signal(signal.SIGTERM, lambda signum, frame: end(f"signal {signal.Signals(signum).name}"))
    signal.signal(signal.SIGINT, lambda signum, frame: end(f"signal {signal.Signals(signum).name}"))
    orphaned = threading.Event()
    threading.Thread(target=_end_with_parent, args=(os.getppid(), end, orphaned),
                     daemon=True).start()
    rig.run()
    if orphaned.is_set():  # nobody listens: skip DDS's teardown, which takes seconds
        os._exit(0)
    return 0


def _end_with_parent(parent: int, end, orphaned: threading.Event, poll_s: float = 0.2) -> None:
    """Stop the rig (and so end its process) once the trial that started it is gone: a stage
    killed mid-trial (kill -9) leaves no rig running on."""
    while os.getppid() == parent:
        time.sleep(poll_s)
    orphaned.set()
    end("the stage's process is gone")


if __name__ == "__main__":
    sys.exit(main())
