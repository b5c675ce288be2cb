"""Hardware pushing trials (paper section 4.2): one trial is one run of the hardware stage
(hardware.stage) against a rig, in the rig's clock.

The rig is `rig.kind`'s (hardware.rig): `sim` starts the simulated rig as its own process for
the trial, with the YAML's profile, the block at the reference's start, on a DDS domain and a
namespace of the trial's own; `dds` is a rig already on the network. The stage's controller is
pipeline.tasks.hw_stage's. Rows: tracking errors against the reference at the same
time and against the path (nearest point), from the rig's truth (only the recorder reads it;
the stage sees the bus alone), the estimate's error, compute times, deadlines, measurement
ages, recovery after each push, stops and their reasons.
"""
from __future__ import annotations

import contextlib
import signal
import tempfile
import threading
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from common.schema import Strict
from formulations.pusher_slider.model import SliderParams
from formulations.pusher_slider.scene import Horizon, PushingLimits, TrackingWeights
from hardware.clock import RigClock
from hardware.live_view import DEFAULT_URL, LiveView
from hardware.mcap_log import McapLog
from hardware.rig import RigConfig, rig_for
from hardware.stage import OPERATOR_STOP, RigLink, StageParams
from pipeline.statuses import INTERRUPTED, MACHINE
from pipeline.tasks.hw_recording import record_hardware
from pipeline.tasks.hw_stage import make_stage, start_pose
from pipeline.tasks.outcome import TrialOutcome
from pipeline.tasks.pushing.recovery import per_push_text, recoveries
from pipeline.tasks.pushing.targets import Reference, check_sticking, duration, reference
from pipeline.tasks.pushing.tracking import tracking_errors
from pipeline.tasks.registry import TASKS, RunFlag, TaskKind


class HwSuccess(Strict):
    """A trial succeeds when it completes the path with no safety stop, its mean tracking error
    is within `tracking_error_mean_m` (m) and the block is back within `recovery_band_m` (m) of
    the reference within `recovery_max_s` (s) after every push."""

    tracking_error_mean_m: float = Field(gt=0)
    recovery_band_m: float = Field(0.02, gt=0)
    recovery_max_s: float = Field(3.0, gt=0)


class HwPushingTask(Strict):
    """The controller's model and weights (`slider`, `limits`, `weights`, `horizon`, as the
    simulated episodes), the reference, the stage and the rig."""

    kind: Literal["hw_pushing"]
    slider: SliderParams
    limits: PushingLimits = PushingLimits()
    weights: TrackingWeights
    horizon: Horizon = Horizon()
    reference: Reference
    initial_control: Literal["feasible", "trivial"] = "feasible"
    stage: StageParams
    rig: RigConfig = RigConfig()
    success: HwSuccess
    record: bool = True
    live: str | None = Field(None, description=(
        "the Rerun viewer (gRPC URL) each trial streams its control steps to as they happen "
        "(hardware.live_view; `--live` sets it); none: a recording at the end only"))

    @model_validator(mode="after")
    def _reference_fits(self):
        """The task's own cross-field checks, run with the task: errors elsewhere in the
        condition (its formulation, its solver) do not hide them."""
        check_task(self)
        return self


def sample(task, rng: np.random.Generator) -> dict:
    """A hardware trial draws nothing: the rig's profile holds its seed."""
    return {}


@contextlib.contextmanager
def _live_view(condition):
    """The trial's live stream to the viewer `task.live` names (hardware/live_view.py), as the
    stage's on_step; None when it names none."""
    url = condition.task.live
    if not url:
        yield None
        return
    view = LiveView(url, f"{condition.name}_live", condition.task.slider.side)
    try:
        yield view.step
    finally:
        view.close()


@contextlib.contextmanager
def _operator_stop():
    """Ctrl-C (SIGINT) during the trial as an event the stage stops on (zero commands for its
    stop hold, the reason recorded), from before the rig starts until the trial's end."""
    event = threading.Event()
    previous = signal.signal(signal.SIGINT, lambda signum, frame: event.set())
    try:
        yield event
    finally:
        signal.signal(signal.SIGINT, previous)


def run(condition, sample: dict, time_limit_s: float) -> TrialOutcome:
    with _operator_stop() as interrupted, _live_view(condition) as on_step:
        return _run(condition, interrupted, on_step)


def _build_solvers(condition, clock: RigClock) -> None:
    """Every solver the trial's stage will use, built (and JIT-compiled: seconds) in this
    process, where solvers are cached, before the rig starts: the stage's first plan from the
    reference's start on a controller then thrown away. Built later, the first plan came out
    of the simulated rig's lifetime, which ran out on a trial with two JIT builds."""
    task = condition.task
    start = start_pose(task)
    make_stage(condition, link=None, clock=clock).first_plan(np.r_[start, 0.0])


def _run(condition, interrupted: threading.Event, on_step) -> TrialOutcome:
    task = condition.task
    clock = RigClock(task.rig.time_scale)
    _build_solvers(condition, clock)
    log_path = Path(tempfile.mkstemp(prefix="stc_cip_trial_", suffix=".mcap")[1])
    start = start_pose(task)
    rig_s = duration(task.reference) + task.stage.ready_timeout_s + 30.0  # with approach
    rig = rig_for(task.rig, clock, start, rig_s)
    log = McapLog(log_path, rig.namespace)
    rig.start()
    try:
        link = rig.link(clock, log)
        steps = make_stage(condition, link, clock, interrupted=interrupted,
                           on_step=on_step).run()
    finally:
        log.close()
        truth = rig.stop(log_path)
    outcome = _outcome(task, steps, truth.poses, link, truth.known)
    outcome.attachments[".mcap"] = log_path
    return outcome


def _outcome(task: HwPushingTask, log, truth: dict, link: RigLink, known: bool) -> TrialOutcome:
    """The row and the trajectories; `truth` is the simulated rig's (`known`) or what the
    tracker observed (a real rig: no estimation error then)."""
    st = {k: np.array(v) for k, v in log.steps.items()}
    track = st["phase"] == "track"
    solved = st["solved"].astype(bool) if len(st["t"]) else np.zeros(0, bool)
    t0 = log.track_start
    tt = truth["t"]
    in_track = (tt >= t0) & (tt <= t0 + duration(task.reference)) if np.isfinite(t0) else \
        np.zeros_like(tt, bool)
    ref = reference(task.reference, tt[in_track] - t0, task.slider)[0]
    block = truth["block"][in_track].T
    err = tracking_errors(block, ref) if in_track.any() else np.zeros(0)
    path = reference(task.reference, np.linspace(0, duration(task.reference), 2000),
                     task.slider)[0][:2]
    nearest = np.min(np.hypot(block[0][:, None] - path[0][None], block[1][:, None]
                              - path[1][None]), axis=1) if in_track.any() else np.zeros(0)
    # the estimate (predicted to the step's time) against the truth then
    est_err = np.array([np.hypot(*(x[:2] - truth["block"][min(np.searchsorted(tt, t),
                                                                 len(tt) - 1)][:2]))
                        for x, t in zip(st["x_pred"], st["t"])])
    per_push = recoveries(truth, tt[in_track], err, task.success.recovery_band_m)
    recovered = [r for r in per_push if np.isfinite(r)]
    compute = st["compute_s"][solved] if solved.any() else np.zeros(0)
    mean_err = _mean(err)
    completed = log.stop_reason == "" and np.isfinite(t0)
    s = task.success
    checks = [(completed, f"stopped: {log.stop_reason}" if log.stop_reason else
               "did not complete the path"),
              (mean_err <= s.tracking_error_mean_m,
               f"mean tracking error {mean_err:.4f} m > {s.tracking_error_mean_m} m"),
              (all(r <= s.recovery_max_s for r in recovered),
               f"recovery {max(recovered, default=0):.2f} s > {s.recovery_max_s} s")]
    reasons = [msg for ok, msg in checks if not ok]
    lag = float(truth["lag_max_s"]) if "lag_max_s" in truth else float("nan")
    starved = bool(reasons) and lag > task.rig.sim.profile.starved_lag_s
    if starved:  # the machine's doing, not the controller's: retried by the next run
        reasons.insert(0, f"starved: the simulated rig fell {lag:.2f} s behind its clock "
                          f"(more than {task.rig.sim.profile.starved_lag_s} s); retried by the "
                          f"next run")
    steps = int(solved.sum())
    failed_statuses, streak = failed_solves(np.asarray(st["status"])[solved],
                                            st["solve_ok"][solved] if steps else np.ones(0, bool))
    metrics = {
        "success": not reasons, "failure_reason": "; ".join(reasons),
        "status": MACHINE if starved else
        (INTERRUPTED if log.stop_reason.startswith(OPERATOR_STOP) else "stopped")
        if log.stop_reason else "completed",
        "rig_lag_max_s": lag,
        "tracking_error_mean_m": mean_err,
        "tracking_error_max_m": float(err.max()) if err.size else float("nan"),
        "path_error_mean_m": _mean(nearest),
        "compute_time_mean_s": _mean(compute),
        "compute_time_p99_s": float(np.percentile(compute, 99)) if compute.size
        else float("nan"),
        "control_rate_hz": float((steps - 1) / np.ptp(st["t"][solved])) if steps > 1 else 0.0,
        "first_plan_time_s": log.first_plan_s,
        "solver_builds": int(np.sum(st["built"][solved])) if steps else 0,
        "control_steps": steps,
        "deadline_misses": int(np.sum(~st["deadline_met"][solved])) if steps else 0,
        "missed_boundaries": log.missed_boundaries,
        "solve_failures": int(np.sum(~st["solve_ok"][solved])) if steps else 0,
        "solve_failure_streak_max": streak,
        "solve_failure_statuses": failed_statuses,
        "measurement_age_mean_s": _mean(st["age_s"][track]) if track.any() else float("nan"),
        "estimation_error_mean_m": _mean(est_err) if known else float("nan"),
        "recovery_time_max_s": float(max(recovered, default=float("nan"))),
        "recovery_times_s": per_push_text(per_push),
        "contact_losses": len(log.losses),
        "stops": log.stop_reason,
        "rig_foreign_commands": int(truth["foreign_commands"]) if "foreign_commands" in truth
        else -1,
        "messages_block_pose": link.received["block_pose"],
        "solver_time_s": float(np.nansum(st["compute_s"])), "iterations":
            int(np.sum(st["iterations"])), "objective": float("nan"),
        "constraint_violation": float("nan"),
    }
    ref_all = reference(task.reference, np.clip(tt - t0, 0, None) if np.isfinite(t0)
                        else np.zeros_like(tt), task.slider)[0]
    # the time origin: the first pose, or the first step when no pose came (a silent rig)
    origin = tt[0] if len(tt) else (st["t"][0] if len(st["t"]) else 0.0)
    trajectories = {"time_s": tt - origin, "x_ref": ref_all, "block_true": truth["block"].T,
                    "pusher_true": truth["pusher"].T, "pushes": truth["pushes"],
                    "step_time_s": st["t"] - origin if len(st["t"]) else np.zeros(0),
                    "compute_time_s": st["compute_s"], "measurement_age_s": st["age_s"],
                    "block_side_m": np.array(task.slider.side), **_step_series(st)}
    return TrialOutcome(metrics=metrics, trajectories=trajectories)


def failed_solves(statuses: np.ndarray, ok: np.ndarray) -> tuple[str, int]:
    """Of a trial's solves, in order: the failed ones' statuses with their counts, commonest
    first ('Maximum_WallTime_Exceeded 12, Restoration_Failed 1'), and the longest run of
    failures in a row (what the stage's `solve_failures_max` stops on)."""
    failed = [str(s) for s, good in zip(statuses, ok) if not good]
    names, counts = np.unique(failed, return_counts=True) if failed else ([], [])
    order = sorted(zip(counts, names), key=lambda c: (-c[0], c[1]))
    runs = np.diff(np.flatnonzero(np.r_[True, np.asarray(ok, bool), True])) - 1
    return ", ".join(f"{n} {c}" for c, n in order), int(runs.max(initial=0))


def _step_series(st: dict) -> dict[str, np.ndarray]:
    """What the live view shows of each control step, for the recording: the phase, whether
    the step solved, missed its deadline or failed its solve, the solver's iterations (0 on a
    step that did not solve), the state estimate (4, steps;
    world frame, m, rad), the reference's pose now (4, steps; NaN off track) and the pusher
    velocity sent (2, steps; m/s)."""
    n = len(st["t"])

    def stacked(key: str, rows: int) -> np.ndarray:
        return np.array(st[key], float).reshape(n, rows).T if n else np.zeros((rows, 0))
    solved = st["solved"].astype(bool) if n else np.zeros(0, bool)
    return {"step_phase": st["phase"].astype(str) if n else np.zeros(0, str),
            "step_deadline_missed": (solved & ~st["deadline_met"].astype(bool)).astype(float)
            if n else np.zeros(0),
            "step_solve_failed": (solved & ~st["solve_ok"].astype(bool)).astype(float)
            if n else np.zeros(0),
            "step_iterations": np.asarray(st["iterations"], float) if n else np.zeros(0),
            "step_estimate": stacked("x", 4), "step_reference": stacked("x_ref", 4),
            "step_command": stacked("v", 2)}


def _mean(a: np.ndarray) -> float:
    return float(np.mean(a)) if np.size(a) else float("nan")


def check_task(task: HwPushingTask) -> None:
    """The reference's file reads as a path, and the reference stays inside the stage's
    workspace (a trial that would end in a workspace stop is refused before anything moves)."""
    try:
        moving_s = duration(task.reference)
    except (ValueError, OSError) as exc:
        raise ValueError(f"task.reference.file: {exc}") from None
    check_sticking(task.reference, task.slider)
    ref = reference(task.reference, np.linspace(0.0, moving_s, 500), task.slider)[0]
    lim = task.stage.safety
    (x0, x1), (y0, y1) = lim.workspace_x_m, lim.workspace_y_m
    out = (ref[0] < x0) | (ref[0] > x1) | (ref[1] < y0) | (ref[1] > y1)
    if out.any():
        i = int(np.argmax(out))
        raise ValueError(f"task.reference leaves task.stage.safety's workspace (x {list(lim.workspace_x_m)}, "
                         f"y {list(lim.workspace_y_m)} m) at ({ref[0, i]:.3f}, {ref[1, i]:.3f}) m")


METRICS = ("first_plan_time_s", "solver_builds", "tracking_error_mean_m", "tracking_error_max_m", "path_error_mean_m",
           "compute_time_mean_s", "compute_time_p99_s", "control_rate_hz", "control_steps",
           "deadline_misses", "missed_boundaries", "solve_failures", "solve_failure_streak_max",
           "measurement_age_mean_s",
           "estimation_error_mean_m", "recovery_time_max_s", "contact_losses",
           "rig_foreign_commands", "rig_lag_max_s")

RUN_FLAGS = (
    RunFlag("--rig", {"choices": ["sim", "dds"], "help": (
        "run against the simulated rig or the rig on DDS (the YAML's rig section gives its "
        "domain and namespace)")}, lambda kind: {"rig": {"kind": kind}}),
    RunFlag("--live", {"nargs": "?", "const": DEFAULT_URL, "metavar": "URL", "help": (
        "stream each trial's control steps to the Rerun viewer at URL as they happen (default "
        f"{DEFAULT_URL}; start `rerun` first)")}, lambda url: {"live": url}, recompute=True),
)

TASKS.register(TaskKind(name="hw_pushing", config=HwPushingTask,
                        formulations=frozenset({"qs_nlp", "qs_miqp"}), sample=sample, run=run,
                        metrics=METRICS, record=record_hardware, episodes=True,
                        one_at_a_time=True,
                        cacheable=lambda c: c.task.rig.kind == "sim",
                        run_flags=RUN_FLAGS,
                        commands=(("dry-run", "pipeline.hardware_commands:dry_run_main"),
                                  ("replay", "pipeline.hardware_commands:replay_main"))))
