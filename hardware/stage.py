"""The hardware stage: the receding-horizon pushing controller (pipeline.controller) against a
rig, in the rig's clock (hardware.clock), through the rig protocol (hardware.bus).

Phases: 'wait' (until both poses arrive), 'approach' (the pusher to `standoff_m` in front of the
pushed face's centre, round the block if it is not in front of that face (hardware.route),
then forward until it touches the face), 'track' (the reference from time 0), 'regain'
(contact lost during tracking, a gap above `contact_lost_m` or the pusher's disc past the
face's end: the approach again, then tracking resumes along the reference's clock), 'retract'
(at the reference's end, the pusher `retract_m` straight away from the block), then 'done' or
'stopped'. The stage is armed before it is built: nothing moves until `run`. The first plan is solved at the end of 'wait',
before the first command (a cold solve, far longer than a period).

Each control period k (its boundary t_k = start + k period): take the latest poses; check
safety (hardware.safety); estimate the state and predict it by the block pose's age with the
input being applied (hardware.estimator); solve with the period as the solver's limit (the
same every step: a limit that moved with the time left made CasADi rebuild the solver at every
step); send the pusher velocity the plan's first input implies, shaped by the safety limits. A failed solve applies the previous plan's input at the elapsed time
(the controller's fallback) and is counted. A solve that ends past its deadline is still sent
at once (it is newer than the previous plan), counted as a miss, and the boundaries it ran
over are skipped. Every step's measurement age, compute time and deadline are recorded.
"""
from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
from pydantic import Field

from formulations.pusher_slider.model import pusher_velocity_world
from common.schema import Strict
from hardware.bus import STATUS_RATE_HZ, Bus, take
from hardware.clock import RigClock
from hardware.estimator import Estimator
from hardware.mcap_log import McapLog
from hardware.messages import planar, status, velocity_command, without_token
from hardware.route import away, next_waypoint, standoff_point
from hardware.safety import Safety, SafetyLimits, clip_norm

OPERATOR_STOP = "operator: interrupted"  # the stop reason of a Ctrl-C (`Stage.interrupted`)


class StageParams(Strict):
    """Control period (s, rig clock), a tracking solve's wall-time limit in periods, approach
    and retract (m, m/s), contact gaps (m), the longest wait for the rig's first poses (s),
    the first plan's time limit (s, host) and how long zero commands follow a stop (s)."""

    period_s: float = Field(1.0 / 30.0, gt=0)
    solve_limit_periods: float = Field(1.0, gt=0, description=(
        "a tracking solve's wall-time limit, in control periods; above 1 a solve may finish "
        "after its deadline (counted as a miss) rather than fail"))
    standoff_m: float = Field(0.02, gt=0)
    approach_speed_mps: float = Field(0.05, gt=0)
    approach_gain_per_s: float = Field(4.0, gt=0)
    contact_tol_m: float = Field(0.002, gt=0)
    contact_lost_m: float = Field(0.01, gt=0)
    retract_m: float = Field(0.05, ge=0)
    ready_timeout_s: float = Field(10.0, gt=0)
    first_plan_limit_s: float = Field(10.0, gt=0)
    stop_hold_s: float = Field(0.3, ge=0)
    safety: SafetyLimits


class RigLink:
    """The stage's end of the protocol: the newest block and pusher poses with their stamps,
    the rig's status, and the command and status writers; every message received and sent
    goes to `log` (an MCAP file) at the rig clock's time. Commands carry `token`, the arming
    token the rig obeys (hardware.messages.velocity_command), and are logged without it."""

    def __init__(self, bus: Bus, clock: RigClock, log: McapLog | None = None,
                 token: str = ""):
        self.clock, self.log, self.token = clock, log, token
        self._block, self._pusher = bus.reader("block_pose"), bus.reader("pusher_pose")
        self._rig = bus.reader("rig_status")
        self._command, self._status = bus.writer("pusher_command"), bus.writer("stage_status")
        self.block: tuple[float, np.ndarray] | None = None
        self.pusher: tuple[float, np.ndarray] | None = None
        self.rig_state, self.rig_reason = "unknown", ""
        self.received = {"block_pose": 0, "pusher_pose": 0, "rig_status": 0}
        self.heartbeat = 0

    def _logged(self, topic: str, msgs: list) -> list:
        if self.log is not None:
            now = self.clock.now()
            for msg in msgs:
                self.log.write(topic, msg, now)
        self.received[topic] += len(msgs)
        return msgs

    def poll(self) -> None:
        for msg in self._logged("block_pose", take(self._block)):
            self.block = planar(msg)
        for msg in self._logged("pusher_pose", take(self._pusher)):
            stamp, pose = planar(msg)
            self.pusher = (stamp, pose[:2])
        for msg in self._logged("rig_status", take(self._rig)):
            self.rig_state, self.rig_reason = msg.state, msg.stop_reason

    def record_step(self, now: float, boundary: float, start: float, phase: str,
                    status: str) -> None:
        """The control step's record (the log's, for a replay)."""
        if self.log is not None:
            self.log.write_step({"now": now, "boundary": boundary, "start": start,
                                 "phase": phase, "status": status}, now)

    def _write(self, writer, topic: str, msg, logged=None) -> None:
        writer.write(msg)
        if self.log is not None:
            self.log.write(topic, msg if logged is None else logged, self.clock.now())

    def send(self, t: float, v: np.ndarray) -> None:
        """A command with the stage's arming token (logged without it)."""
        msg = velocity_command(t, *v, token=self.token)
        self._write(self._command, "pusher_command", msg, without_token(msg))

    def publish_status(self, t: float, state: str, reason: str, scale: float) -> None:
        self.heartbeat += 1
        self._write(self._status, "stage_status",
                    status(t, self.heartbeat, state, reason, scale))


@dataclass
class StageLog:
    """What a run did, one entry per control step (times on the rig clock, s)."""

    steps: dict[str, list] = field(default_factory=lambda: {k: [] for k in (
        "t", "phase", "solved", "built", "age_s", "compute_s", "deadline_met", "solve_ok", "status",
        "iterations", "x",
        "x_pred", "x_ref", "u", "v", "gap_m", "pusher_xy", "block_stamp")})
    track_start: float = math.nan
    losses: list[float] = field(default_factory=list)  # rig times contact was lost
    stop_reason: str = ""
    missed_boundaries: int = 0
    first_plan_s: float = math.nan

    def add(self, **row) -> None:
        for k, v in row.items():
            self.steps[k].append(v)


class Stage:
    """One trial: `controller` (a RecedingHorizonController), `reference(times) -> (states
    (4, T), inputs)` over `duration_s` of tracking, the controller's slider model and the
    pusher's radius (m) for the estimate. `on_step(row, horizon)`, if given, sees every
    control step's row and the plan's predicted states (4, N+1) or None, after the command
    went out (live viewing)."""

    def __init__(self, params: StageParams, controller, reference, duration_s: float,
                 slider, pusher_radius_m: float, link: RigLink, clock: RigClock,
                 limit_solves: bool = True, interrupted: threading.Event | None = None,
                 on_step: Callable[[dict, np.ndarray | None], None] | None = None):
        self.p, self.ctrl, self.reference = params, controller, reference
        self.duration_s = duration_s
        self.slider, self.radius = slider, pusher_radius_m
        self.estimator = Estimator(slider, pusher_radius_m)
        self.link, self.clock = link, clock
        self.limit_solves = limit_solves  # False: no deadline as the limit (a replay)
        self.safety = Safety(params.safety)
        self.log = StageLog()
        # set by the operator (Ctrl-C): the stage stops at its next step
        self.interrupted = interrupted or threading.Event()
        self.on_step = on_step
        self.start = math.nan  # set by run (or a replay)
        self.phase = "wait"
        self.last_solve_t: float | None = None
        self.u_applied: np.ndarray | None = None
        self.retract_target: np.ndarray | None = None
        self.stop_until: float | None = None

    @staticmethod
    def _world(block: np.ndarray, point: np.ndarray) -> np.ndarray:
        """A point of the block's frame in the world frame (m)."""
        c, s = math.cos(block[2]), math.sin(block[2])
        return block[:2] + np.array([c * point[0] - s * point[1], s * point[0] + c * point[1]])

    def _approach(self, block: np.ndarray, pusher_xy: np.ndarray, gap: float) -> np.ndarray:
        """The approach's velocity (m/s, world): straight at the face's centre from in front
        of the face (its disc within the face's ends) closer than the standoff, or from within
        2 mm of the standoff point (so a pusher that fell back from the face returns to it at
        once); else on to the route's next waypoint."""
        p, half = self.p, 0.5 * self.slider.side
        at = self.estimator.block_frame(block, pusher_xy)
        in_front = at[0] < -half and self.estimator.on_face(block, pusher_xy)
        near_standoff = np.hypot(*(at - standoff_point(half, self.radius, p.standoff_m))) < 2e-3
        aligned = in_front and (gap < p.standoff_m or near_standoff)
        target = standoff_point(half, self.radius, 0.0) if aligned else \
            next_waypoint(at, half, self.radius, p.standoff_m)
        return self._move_to(self._world(block, target), pusher_xy, p.approach_speed_mps)

    def _move_to(self, target: np.ndarray, pusher: np.ndarray, speed: float) -> np.ndarray:
        return clip_norm(self.p.approach_gain_per_s * (target - pusher), speed)

    def first_plan(self, x: np.ndarray) -> None:
        """The episode's first solve (nothing to warm-start from) from the block where it is
        with the pusher at the face's centre, at the reference's time 0: before the first
        command (a cold solve can outlast the rig's watchdog), untimed, its time recorded. The
        controller then solves once more from that plan with the tracking solver and its
        limit, so the tracking solver is built (and JIT-compiled: seconds) before anything
        moves, not at the first tracking step."""
        h, n = self.ctrl.h, self.ctrl.problem.horizon.n
        x_ref = self.reference(h * np.arange(n + 1))[0]
        t0 = time.perf_counter()
        self.ctrl.solve(x, x_ref, 0.0, 0.0, self.p.first_plan_limit_s)
        self.ctrl.solve(x, x_ref, 0.0, 0.0, self.solve_limit_s())
        self.log.first_plan_s = self.clock.scale * (time.perf_counter() - t0)

    def solve_limit_s(self) -> float:
        """A tracking solve's wall-time limit (host s): `solve_limit_periods` periods, one limit
        for every step (a solver is built once per option set, and a limit that moved with
        the time left rebuilt it at every step); a replay's, unlimited by the clock, is the
        first plan's."""
        if not self.limit_solves:
            return self.p.first_plan_limit_s
        return self.clock.host_duration(self.p.solve_limit_periods * self.p.period_s)

    def run(self) -> StageLog:
        """The trial in real time on the rig's clock: a step at every period's boundary. An
        error inside the loop stops the trial: a zero command and the stop go out at once
        (not after the rig's watchdog), then the error is raised."""
        p, clock, link = self.p, self.clock, self.link
        self.start = clock.now()
        k, next_status = 0, self.start
        try:
            while True:
                boundary = self.start + k * p.period_s
                clock.sleep_until(boundary)
                link.poll()
                now = clock.now()
                if now >= next_status:
                    link.publish_status(now, self.phase, self.safety.reason or "", clock.scale)
                    next_status += 1.0 / STATUS_RATE_HZ
                if not self.step(now, boundary):
                    break
                k += 1
                late = math.floor((clock.now() - self.start) / p.period_s) + 1
                if late > k:
                    self.log.missed_boundaries += late - k
                    k = late
        except BaseException as exc:
            self.safety.stop(f"stage error: {type(exc).__name__}: {exc}")
            self.phase, self.log.stop_reason = "stopped", self.safety.reason
            link.send(clock.now(), np.zeros(2))
            link.publish_status(clock.now(), self.phase, self.safety.reason, clock.scale)
            raise
        link.publish_status(clock.now(), self.phase, self.safety.reason or "", clock.scale)
        return self.log

    def step(self, now: float, boundary: float) -> bool:
        """One control step at rig time `now` (the poses polled just before) of the period
        starting at `boundary`; False once the trial is over. The clock is read once more, when
        the command goes out (its stamp, and whether the deadline was met), so a replay that
        gives the same poses and the same two times makes the same decisions."""
        status = self._step(now, boundary)
        self.link.record_step(now, boundary, self.start, self.phase, status)
        return status != "over"

    def _send(self, v: np.ndarray, pusher_xy: np.ndarray) -> tuple[np.ndarray, float]:
        sent = self.safety.shape(v, pusher_xy, self.p.period_s)
        done = self.clock.now()
        self.link.send(done, sent)
        return sent, done

    def _step(self, now: float, boundary: float) -> str:
        p, link = self.p, self.link
        if self.interrupted.is_set():
            self.safety.stop(OPERATOR_STOP)
        if link.rig_state == "stopped":
            self.safety.stop(f"rig stopped: {link.rig_reason}")
        have = link.block is not None and link.pusher is not None
        if self.phase == "wait" and not have and now - self.start > p.ready_timeout_s:
            self.safety.stop(f"no poses from the rig within {p.ready_timeout_s} s")
        if have:  # checked before anything is estimated or solved from them
            block_t, block = link.block
            pusher_xy = link.pusher[1]
            age = now - block_t
            self.safety.check_poses(block[:2], pusher_xy, age)
        if self.safety.reason is not None:
            if self.stop_until is None:
                self.stop_until, self.phase = now + p.stop_hold_s, "stopped"
                self.log.stop_reason = self.safety.reason
            self._send(np.zeros(2), np.zeros(2))
            return "over" if now >= self.stop_until else "stopping"
        if not have:
            return "waiting"
        x = self.estimator.state(block, pusher_xy)
        x_pred = self.estimator.predict(x, self.u_applied if self.phase == "track" else None, age)
        gap = self.estimator.gap(x[:3], pusher_xy)
        on_face = self.estimator.on_face(x[:3], pusher_xy)
        row = dict(t=now, solved=False, built=False, age_s=age, compute_s=0.0, deadline_met=True,
                   solve_ok=True, status="", iterations=0, x=x, x_pred=x_pred, x_ref=np.full(4, np.nan),
                   u=np.full(3, np.nan), gap_m=gap, pusher_xy=pusher_xy, block_stamp=block_t)
        status = "moved"
        if self.phase == "wait":  # the first plan before anything moves (the rig is idle)
            self.first_plan(np.r_[x[:3], 0.0])
            self.phase = "approach"
            return "planned"
        if self.phase in ("approach", "regain"):
            v = self._approach(x[:3], pusher_xy, gap)
            if on_face and gap < p.contact_tol_m:
                if self.phase == "approach":
                    self.log.track_start = now
                self.phase, v = "track", np.zeros(2)
                self.last_solve_t = None
        elif self.phase == "track":
            tau = now - self.log.track_start
            if tau >= self.duration_s:
                self.phase = "retract"
                at = self.estimator.block_frame(x[:3], pusher_xy)
                self.retract_target = self._world(
                    x[:3], at + p.retract_m * away(at, 0.5 * self.slider.side))
                v = np.zeros(2)
            elif gap > p.contact_lost_m or not on_face:
                self.phase, v = "regain", np.zeros(2)
                self.log.losses.append(now)
            else:
                deadline = boundary + p.period_s
                h, n = self.ctrl.h, self.ctrl.problem.horizon.n
                x_ref = self.reference(tau + h * np.arange(n + 1))[0]
                elapsed = 0.0 if self.last_solve_t is None else now - self.last_solve_t
                t0 = time.perf_counter()
                u0, res, horizon, _ = self.ctrl.solve(x_pred, x_ref, tau, elapsed,
                                                      self.solve_limit_s())
                compute = self.clock.scale * (time.perf_counter() - t0)
                self.last_solve_t, self.u_applied = now, u0
                v = np.zeros(2) if u0 is None else \
                    np.array(pusher_velocity_world(x_pred, u0, self.slider, np))
                sent, done = self._send(v, pusher_xy)
                met = done <= deadline
                self.safety.count_solve(bool(res.success))
                self.safety.count_deadline(met)
                row.update(solved=True, compute_s=compute, deadline_met=met,
                           solve_ok=bool(res.success), status=str(res.status),
                           built=res.extras.get("build_time_s", 0.0) > 0,
                           iterations=res.iterations, x_ref=x_ref[:, 0],
                           u=np.full(3, np.nan) if u0 is None else u0)
                self._add(row, sent, horizon)
                return res.status
        elif self.phase == "retract":
            v = self._move_to(self.retract_target, pusher_xy, p.approach_speed_mps)
            if np.hypot(*(self.retract_target - pusher_xy)) < 2e-3:
                self.phase, v = "done", np.zeros(2)
        else:  # done
            self._send(np.zeros(2), pusher_xy)
            return "over"
        sent, _ = self._send(v, pusher_xy)
        self._add(row, sent, None)
        return status

    def _add(self, row: dict, sent: np.ndarray, horizon: np.ndarray | None) -> None:
        self.log.add(phase=self.phase, v=sent, **row)
        if self.on_step is not None:
            self.on_step(dict(row, phase=self.phase), horizon)
