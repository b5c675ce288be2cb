"""Closed-loop quasi-static pushing: one trial is one episode (paper section 3.4).

Every control period the controller (formulation + solver) is solved from the measured state
over a horizon of N steps of h along the reference (held at its end), warm-started from its
previous solution, primal and dual, moved on by the control period (pipeline.controller).
Its first input (fn, ft, dpy) is
mapped through the motion model to a world-frame pusher velocity held over the period on the
plant the YAML names (the exact motion-cone plant or MuJoCo). A
failed solve is counted and the previous plan's next input is applied (zero velocity if there
is none). A controller with an `initial_solver` solves the first problem (no previous solution
to shift) with it, before the first command; the control-step statistics leave that solve
out and `init_solve_time_s` reports it. A solver's derivative check at the start of a
solve (SNOPT's Verify level) is left out of the step times and reported apart
(`verify_time_median_s`, `verify_time_total_s`). The NLP controllers see only the reference states;
the MIQP controller is linearised about the reference states with nominal inputs (the
reference's sticking inputs if `initial_control` is feasible, zeros if trivial), as Hogan &
Rodriguez's baseline.
"""
from __future__ import annotations

from typing import Annotated, Literal, Union

import numpy as np
from pydantic import Field, model_validator

from formulations.pusher_slider.model import SEPARATE, SliderParams, pusher_velocity_world, slip_modes
from formulations.pusher_slider.scene import (Horizon, PushingLimits, TrackingWeights,
                                              check_contact_limit)
from common.schema import Strict
from pipeline.controller import RecedingHorizonController
from pipeline.tasks.outcome import TrialOutcome
from pipeline.tasks.pushing.recording import record_pushing
from pipeline.tasks.pushing.targets import Reference, check_sticking, duration, reference
from pipeline.tasks.pushing.tracking import predicted_positions, tracking_metrics
from pipeline.tasks.registry import TASKS, TaskKind
from plants.exact_plant import MotionConePlantConfig
from plants.registry import PLANTS, plant_configs


class EpisodeSuccess(Strict):
    """Episode success: final position error (m), the slider never farther than `workspace_m`
    from the reference, the pusher off the face at most `max_off_face_s` in all."""

    final_error_m: float = Field(gt=0)
    workspace_m: float = Field(gt=0)
    max_off_face_s: float = Field(ge=0)
    slip_threshold: float = Field(1e-3, gt=0, description="m/s, |dpy| above this is sliding")


PlantConfig = Annotated[Union[plant_configs("pusher_slider")], Field(discriminator="kind")]


class QsMpcTask(Strict):
    """Closed-loop tracking: a controller re-solved every control period drives a plant (the
    exact motion-cone plant or MuJoCo) along a reference from a perturbed start; its first input
    is applied as a world-frame pusher velocity held over the period."""

    kind: Literal["qs_mpc"]
    slider: SliderParams = SliderParams()
    limits: PushingLimits = PushingLimits()
    weights: TrackingWeights
    horizon: Horizon = Horizon()
    control_period_s: float | None = Field(None, gt=0, description="s; default: horizon.h")
    reference: Reference
    perturbation: tuple[float, float, float, float] = Field(
        description="start drawn uniformly within +-[x m, y m, theta rad, py m] of the reference")
    initial_control: Literal["feasible", "trivial"] = Field(
        description="first initial guess / MIQP nominal inputs: the reference's own sticking "
                    "inputs, or zeros")
    success: EpisodeSuccess
    plant: PlantConfig = MotionConePlantConfig(kind="motion_cone")
    record: bool = True

    @property
    def period(self) -> float:
        return self.control_period_s or self.horizon.h

    @model_validator(mode="after")
    def _consistent(self):
        check_contact_limit(self)
        if self.perturbation[3] > self.limits.py_max:
            raise ValueError(f"perturbation[3] ({self.perturbation[3]} m, the contact point's) "
                             f"exceeds limits.py_max ({self.limits.py_max} m)")
        if self.period > self.horizon.n * self.horizon.h:
            raise ValueError(f"control_period_s ({self.period} s) is longer than the horizon "
                             f"horizon.n * horizon.h ({self.horizon.n * self.horizon.h:g} s)")
        if self.success.final_error_m > self.success.workspace_m:
            raise ValueError(f"success.final_error_m ({self.success.final_error_m} m) exceeds "
                             f"success.workspace_m ({self.success.workspace_m} m)")
        if self.plant.kind == "mujoco" and self.plant.support_radius_m >= 0.5 * self.slider.side:
            raise ValueError(f"plant.support_radius_m ({self.plant.support_radius_m} m) does not "
                             f"fit under the box: it must be below half of slider.side "
                             f"({self.slider.side} m)")
        return self


def sample(task, rng: np.random.Generator) -> dict:
    """Initial perturbation of [x, y, theta, py] (m, m, rad, m), uniform within the task's bounds."""
    d = rng.uniform(-1.0, 1.0, 4) * np.asarray(task.perturbation)
    return {f"start_d{k}": float(v) for k, v in zip(("x", "y", "theta", "py"), d)}


def controller(condition, u_nominal) -> RecedingHorizonController:
    """The condition's controller, its measured states bounded by |py| <= py_max."""
    task = condition.task
    bound = np.array([np.inf, np.inf, np.inf, task.limits.py_max])
    return RecedingHorizonController(condition.formulation, task, condition.solver, u_nominal,
                                     -bound, bound, initial_solver=condition.initial_solver)


def run(condition, sample: dict, time_limit_s: float) -> TrialOutcome:
    task = condition.task
    params = task.slider
    n, h, dt = task.horizon.n, task.horizon.h, task.period
    thr = task.success.slip_threshold
    steps = int(np.ceil(duration(task.reference) / dt - 1e-9))
    start = reference(task.reference, np.array([0.0]), params)[0][:, 0]
    x = start + np.array([sample[f"start_d{k}"] for k in ("x", "y", "theta", "py")])
    x[3] = np.clip(x[3], -task.limits.py_max, task.limits.py_max)

    def u_nominal(t: float) -> np.ndarray:
        u = reference(task.reference, t + h * np.arange(n), params)[1]
        return u if task.initial_control == "feasible" else np.zeros_like(u)

    ctrl = controller(condition, u_nominal)
    plant = PLANTS.get(task.plant.kind).make(task.plant, params, x, thr)
    x = plant.measurement().state
    rec = {k: [] for k in ("x", "x_ref", "u", "mode_plan", "mode_plant", "solve_s", "iters",
                           "viol", "ok", "build_s", "horizon", "gap", "limited", "v", "initial",
                           "verify_s", "function_s", "function_calls")}
    off_face_s, left_workspace = 0.0, False
    for k in range(steps):
        t = k * dt
        x_ref = reference(task.reference, t + h * np.arange(n + 1), params)[0]
        # the same limit every step: a solver is built once per option set (the sandbox
        # enforces the episode's own limit)
        u0, res, predicted, initial = ctrl.solve(x, x_ref, t, dt, time_limit_s)
        rec["initial"].append(initial)
        rec["horizon"].append(np.full((4, n + 1), np.nan) if predicted is None else predicted)
        rec["gap"].append(res.extras.get("mip_gap", np.nan))
        rec["limited"].append(bool(res.extras.get("time_limited", False)))
        rec["x"].append(x)
        rec["x_ref"].append(x_ref[:, 0])
        rec["solve_s"].append(res.wall_time_s)
        rec["iters"].append(res.iterations)
        rec["viol"].append(res.constraint_violation)
        rec["ok"].append(res.success)
        rec["build_s"].append(res.extras.get("build_time_s", 0.0))
        rec["verify_s"].append(res.extras.get("verify_time_s", 0.0))
        rec["function_s"].append(res.extras.get("function_time_s", np.nan))
        rec["function_calls"].append(res.extras.get("function_calls", np.nan))
        u0 = np.zeros(3) if u0 is None else u0
        v = np.array(pusher_velocity_world(x, u0, params, np)) if np.any(u0) else np.zeros(2)
        plant.command(v)
        plant.advance(dt)
        measured = plant.measurement()
        x, mode = measured.state, measured.mode
        rec["u"].append(u0)
        rec["v"].append(v)
        rec["mode_plan"].append(int(slip_modes(np.array([u0[2]]), thr)[0]))
        rec["mode_plant"].append(mode)
        off_face_s += dt if mode == SEPARATE else 0.0
        if np.hypot(*(x[:2] - reference(task.reference, np.array([t + dt]), params)[0][:2, 0])) \
                > task.success.workspace_m:
            left_workspace = True
            break
    rec["x"].append(x)
    times = dt * np.arange(len(rec["x"]))
    x_all = np.array(rec["x"]).T
    ref_all = reference(task.reference, times, params)[0]
    final_ref = reference(task.reference, np.array([duration(task.reference)]), params)[0][:, 0]
    tracking = tracking_metrics(x_all, ref_all, final_ref)
    final_err = tracking["final_error_m"]
    s = task.success
    checks = [(not left_workspace, f"left the workspace ({s.workspace_m} m from the reference)"),
              (final_err <= s.final_error_m, f"final error {final_err:.4f} m > {s.final_error_m} m"),
              (off_face_s <= s.max_off_face_s,
               f"pusher off the face for {off_face_s:.2f} s > {s.max_off_face_s} s")]
    reasons = [msg for ok, msg in checks if not ok]
    ahead = predicted_positions(np.array(rec["horizon"]), h, dt)
    prediction_err = np.hypot(*(ahead - x_all[:2, 1:]))  # model against plant
    plan_err = np.hypot(*(ahead - ref_all[:2, 1:]))  # what the plan aims for
    solve_s, initial = np.array(rec["solve_s"]), np.array(rec["initial"], dtype=bool)
    step_s = solve_s[~initial] if np.any(~initial) else np.full(1, np.nan)
    plan_modes, plant_modes = np.array(rec["mode_plan"]), np.array(rec["mode_plant"])
    metrics = {
        "success": not reasons, "failure_reason": "; ".join(reasons),
        "status": "completed" if not left_workspace else "left workspace",
        "solver_time_s": float(solve_s.sum()), "iterations": int(np.sum(rec["iters"])),
        "objective": float("nan"), "constraint_violation": float(np.max(rec["viol"])),
        "solve_time_median_s": float(np.median(step_s)),
        "solve_time_p90_s": float(np.percentile(step_s, 90)),
        "solve_time_max_s": float(step_s.max()),
        "init_solve_time_s": float(solve_s[initial].sum()),
        "solve_fail_count": int(np.sum(~np.array(rec["ok"]))),
        **tracking,
        "prediction_error_mean_m": float(np.nanmean(prediction_err)),
        "plan_error_mean_m": float(np.nanmean(plan_err)),
        "mode_agreement": float(np.mean(plan_modes == plant_modes)),
        "control_steps": len(solve_s), "off_face_s": off_face_s,
        "build_time_s": float(np.sum(rec["build_s"])),
        "verify_time_median_s": float(np.median(rec["verify_s"])),
        "verify_time_total_s": float(np.sum(rec["verify_s"])),
        **step_functions(np.array(rec["function_s"], float),
                         np.array(rec["function_calls"], float), initial),
        "mip_gap_max": float(np.nanmax(rec["gap"])) if np.any(np.isfinite(rec["gap"]))
        else float("nan"),
        "time_limited_count": int(np.sum(rec["limited"])),
        **step_iterations(np.array(rec["iters"]), initial, dt * np.arange(len(solve_s)) + n * h,
                          duration(task.reference)),
        **plant.describe(),
    }
    u_all = np.array(rec["u"]).T
    trajectories = {"time_s": times, "x_ref": ref_all, "x_rollout": x_all, "u_plan": u_all,
                    "mode_plan": plan_modes, "mode_plant": plant_modes,
                    "solve_time_s": solve_s, "initial_solve": initial,
                    "slider_side_m": np.array(params.side),
                    "x_horizon": np.array(rec["horizon"]), "iterations": np.array(rec["iters"]),
                    "pusher_velocity_world": np.array(rec["v"]).T,
                    "constraint_violation": np.array(rec["viol"], dtype=float)}
    return TrialOutcome(metrics=metrics, trajectories=trajectories)


def _median(values: np.ndarray, mask: np.ndarray) -> float:
    """The median of `values` where `mask` holds; nan where it holds nowhere."""
    return float(np.median(values[mask])) if np.any(mask) else float("nan")


def step_iterations(iters: np.ndarray, initial: np.ndarray, horizon_end_s: np.ndarray,
                    end_s: float) -> dict:
    """The solver's iterations a control step (median), over the warm steps, over those whose
    horizon ends before the reference does, and over those whose horizon reaches past its end
    (`horizon_end_s`, the time the horizon's last knot stands for, s): nan where none."""
    warm, past = ~initial, horizon_end_s > end_s + 1e-9
    return {"step_iterations_median": _median(iters, warm),
            "step_iterations_median_before_end": _median(iters, warm & ~past),
            "step_iterations_median_past_end": _median(iters, warm & past)}


def step_functions(function_s: np.ndarray, calls: np.ndarray, initial: np.ndarray) -> dict:
    """Over the warm steps, the median time (s) a step's solve spent in the evaluations the
    solver asked for and the median number of them; nan for solvers that do not say."""
    warm = ~initial & np.isfinite(function_s)
    return {"function_time_median_s": _median(function_s, warm),
            "function_calls_median": _median(calls, warm)}


METRICS = ("solve_time_median_s", "solve_time_p90_s", "solve_time_max_s", "init_solve_time_s",
           "solve_fail_count", "tracking_error_mean_m", "tracking_error_max_m",
           "cross_track_error_mean_m", "along_track_error_mean_m", "final_error_m",
           "orientation_error_mean_rad", "prediction_error_mean_m", "plan_error_mean_m",
           "mode_agreement", "control_steps", "off_face_s", "build_time_s",
           "verify_time_median_s", "verify_time_total_s", "mip_gap_max",
           "time_limited_count", "plant_limit_surface_c_m", "step_iterations_median",
           "step_iterations_median_before_end", "step_iterations_median_past_end",
           "function_time_median_s", "function_calls_median")


def check(condition) -> None:
    check_sticking(condition.task.reference, condition.task.slider)


TASKS.register(TaskKind(name="qs_mpc", config=QsMpcTask,
                        formulations=frozenset({"qs_nlp", "qs_miqp"}), sample=sample, run=run,
                        metrics=METRICS, record=record_pushing, episodes=True, check=check,
                        compute_bound=True))
