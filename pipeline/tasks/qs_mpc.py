"""Closed-loop quasi-static pushing: one trial is one episode (paper section 3.4).

Every control period the controller (formulation + solver) is solved from the measured state
over a horizon of N steps of h along the reference (held at its end), warm-started from its
previous solution, primal and dual, moved one stage on. Its first input (fn, ft, dpy) is
mapped through the motion model to a world-frame pusher velocity held over the period on the
plant the YAML names (the exact motion-cone plant or MuJoCo). A
failed solve is counted and the previous plan's next input is applied (zero velocity if there
is none). A controller with an `initial_solver` solves the first problem (no previous solution
to shift) with it, before the first command; the control-step statistics leave that solve
out and `init_solve_time_s` reports it. The NLP controllers see only the reference states;
the MIQP controller is linearised about the reference states with nominal inputs (the
reference's sticking inputs if `initial_control` is feasible, zeros if trivial), as Hogan &
Rodriguez's baseline.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from formulations.pusher_slider.miqp import HybridSettings, build_hybrid_miqp
from formulations.pusher_slider.model import SliderParams, pusher_velocity_world
from formulations.pusher_slider.nlp import (PushingLimits, TrackingWeights, build_pushing_nlp,
                                            inputs_of)
from formulations.pusher_slider.plant import SEPARATE
from formulations.pusher_slider.references import duration, reference
from pipeline.tasks.outcome import TrialOutcome
from pipeline.tasks.pushing_execution import make_plant, slip_modes
from pipeline.tasks.qs_planning import friction_model
from solvers.registry import get_solver


def sample(task, rng: np.random.Generator) -> dict:
    """Initial perturbation of [x, y, theta, py] (m, m, rad, m), uniform within the task's bounds."""
    d = rng.uniform(-1.0, 1.0, 4) * np.asarray(task.perturbation)
    return {f"start_d{k}": float(v) for k, v in zip(("x", "y", "theta", "py"), d)}


def shifted(a: np.ndarray) -> np.ndarray:
    """Drop the first column, repeat the last: a plan moved one step on."""
    return np.concatenate([a[:, 1:], a[:, -1:]], axis=1)


class ControlStep(NamedTuple):
    """One solve: the first input (3,) or None, the solver's result, the predicted horizon
    states (4, N+1) or None, and whether the initial solver made it."""

    u0: np.ndarray | None
    result: object
    horizon: np.ndarray | None
    initial: bool


def control_step_times(trajectories: dict) -> np.ndarray:
    """Solve wall times (s) of an episode's control steps, the initial solve left out."""
    return trajectories["solve_time_s"][~trajectories["initial_solve"]]


class Controller:
    """One formulation + solver, re-solved every control period with its last plan shifted;
    the episode's first problem by the condition's initial solver, if it names one."""

    def __init__(self, condition, params: SliderParams, u_nominal):
        task = condition.task
        self.params = params
        self.limits = PushingLimits(**task.limits.model_dump())
        self.weights = TrackingWeights(**task.weights.model_dump())
        self.n, self.h = task.horizon.n, task.horizon.h
        self.formulation = condition.formulation
        self.backend = get_solver(condition.solver.name)
        self.settings = condition.solver
        init = condition.initial_solver
        self.initial = (get_solver(init.name), init) if init else None
        self.u_nominal = u_nominal  # t -> (3, N) nominal inputs over the horizon from t
        self.plan: tuple[np.ndarray, np.ndarray] | None = None  # states (4, N+1), inputs (3, N)
        self.warm: tuple | None = None  # NLP start for the next step: (w, lam_x, lam_g)

    def _nominal_guess(self, x: np.ndarray, x_ref: np.ndarray, t: float) -> dict:
        """First step: the reference states from the measured state, the nominal inputs."""
        states = x_ref.copy()
        states[:, 0] = x
        return {"x": states, "u": self.u_nominal(t)}

    def solve(self, x: np.ndarray, x_ref: np.ndarray, t: float, time_limit_s: float) -> ControlStep:
        """Solve from the measured state x along the reference states x_ref (4, N+1) at time t (s).

        A measured face coordinate past the model's bound |py| <= py_max (a round pusher at the
        face's end) is projected onto it: the NLP would be infeasible from there."""
        x = np.array(x, dtype=float)
        x[3] = np.clip(x[3], -self.limits.py_max, self.limits.py_max)
        if self.formulation.kind == "qs_miqp":
            f = self.formulation
            hybrid = HybridSettings(tuple(f.sections), tuple(f.mode_weights), f.big_m_force,
                                    f.big_m_velocity, f.condensed)
            miqp = build_hybrid_miqp(self.params, self.limits, self.weights, hybrid, self.h, x,
                                     x_ref, self.u_nominal(t))
            res = self.backend.solve(miqp, self.settings, time_limit_s)
            sol = miqp.decode(res.solution) if res.success else None
            plan = (sol["x"], sol["u"]) if sol else None
            initial = False
        else:
            guess = None if self.warm else self._nominal_guess(x, x_ref, t)
            problem = build_pushing_nlp(self.params, self.limits, self.weights,
                                        friction_model(self.formulation.friction), self.h, x,
                                        x_ref, guess, self.formulation.integrator)
            if self.warm:  # the last solution, primal and dual, moved one stage on
                problem = problem.started_from(*self.warm, stages=1.0)
                first = problem.var_index["x"][0][0]
                problem.w0[first:first + 4] = x
            initial = self.warm is None and self.initial is not None
            backend, settings = self.initial if initial else (self.backend, self.settings)
            res = backend.solve(problem, settings, time_limit_s)
            sol = problem.decode(res.solution)
            plan = (sol["x"], inputs_of(sol)) if res.success else None
            if res.success:
                self.warm = (res.solution, res.lam_x, res.lam_g)
            elif self.warm:
                self.warm = (problem.w0, problem.lam_x0, problem.lam_g0)
        if plan is None:  # fallback: the previous plan's next input, or stop
            u0 = shifted(self.plan[1])[:, 0] if self.plan is not None else None
            self.plan = (shifted(self.plan[0]), shifted(self.plan[1])) if self.plan else None
            return ControlStep(u0, res, None, initial)
        self.plan = plan
        return ControlStep(plan[1][:, 0], res, plan[0], initial)


def predicted_positions(horizons: np.ndarray, h: float, dt: float) -> np.ndarray:
    """Slider position (2, steps) that each control step's plan predicts one control period
    `dt` (s) ahead, interpolated linearly between its knots h (s) apart; world frame, m."""
    j = dt / h
    lo = int(np.floor(j))
    w = j - lo
    return ((1 - w) * horizons[:, :2, lo] + w * horizons[:, :2, min(lo + 1, horizons.shape[2] - 1)]).T


def track_errors(position: np.ndarray, ref_pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Signed position errors (m) in the reference's path frame, per sample: across the path,
    positive toward the inside of the reference's turn (to the left of travel where it runs
    straight), and along it, positive ahead. position (2, T) and ref_pose (3+, T) in the world
    frame, the reference's heading being its direction of travel, sampled uniformly in time."""
    e = position - ref_pose[:2]
    c, s = np.cos(ref_pose[2]), np.sin(ref_pose[2])
    turn = np.sign(np.gradient(np.unwrap(ref_pose[2]))) if ref_pose.shape[1] > 1 else np.ones(1)
    turn[turn == 0] = 1.0
    return turn * (c * e[1] - s * e[0]), c * e[0] + s * e[1]


def run(condition, sample: dict, time_limit_s: float) -> TrialOutcome:
    task = condition.task
    params = SliderParams(**task.slider.model_dump())
    n, h, dt = task.horizon.n, task.horizon.h, task.period
    thr = task.success.slip_threshold
    steps = int(np.ceil(duration(task.reference) / dt - 1e-9))
    start = reference(task.reference, np.array([0.0]), params)[0][:, 0]
    x = start + np.array([sample[f"start_d{k}"] for k in ("x", "y", "theta", "py")])
    x[3] = np.clip(x[3], -task.limits.py_max, task.limits.py_max)

    def u_nominal(t: float) -> np.ndarray:
        u = reference(task.reference, t + h * np.arange(n), params)[1]
        return u if task.initial_control == "feasible" else np.zeros_like(u)

    ctrl = Controller(condition, params, u_nominal)
    plant = make_plant(task.plant, params, x, thr)
    x = plant.state
    rec = {k: [] for k in ("x", "x_ref", "u", "mode_plan", "mode_plant", "solve_s", "iters",
                           "viol", "ok", "build_s", "horizon", "gap", "limited", "v", "initial")}
    off_face_s, left_workspace = 0.0, False
    for k in range(steps):
        t = k * dt
        x_ref = reference(task.reference, t + h * np.arange(n + 1), params)[0]
        # the same limit every step: a solver is built once per option set (the sandbox
        # enforces the episode's own limit)
        u0, res, predicted, initial = ctrl.solve(x, x_ref, t, time_limit_s)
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
        u0 = np.zeros(3) if u0 is None else u0
        v = np.array(pusher_velocity_world(x, u0, params, np)) if np.any(u0) else np.zeros(2)
        x, mode = plant.step(v, dt)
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
    err = np.hypot(*(x_all[:2] - ref_all[:2]))
    cross, along = track_errors(x_all[:2], ref_all)
    ang = np.abs(np.arctan2(np.sin(x_all[2] - ref_all[2]), np.cos(x_all[2] - ref_all[2])))
    final_ref = reference(task.reference, np.array([duration(task.reference)]), params)[0][:, 0]
    final_err = float(np.hypot(*(x[:2] - final_ref[:2])))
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
        "tracking_error_mean_m": float(err.mean()), "tracking_error_max_m": float(err.max()),
        "cross_track_error_mean_m": float(cross.mean()),
        "along_track_error_mean_m": float(along.mean()),
        "final_error_m": final_err, "orientation_error_mean_rad": float(ang.mean()),
        "prediction_error_mean_m": float(np.nanmean(prediction_err)),
        "plan_error_mean_m": float(np.nanmean(plan_err)),
        "mode_agreement": float(np.mean(plan_modes == plant_modes)),
        "control_steps": len(solve_s), "off_face_s": off_face_s,
        "build_time_s": float(np.sum(rec["build_s"])),
        "mip_gap_max": float(np.nanmax(rec["gap"])) if np.any(np.isfinite(rec["gap"]))
        else float("nan"),
        "time_limited_count": int(np.sum(rec["limited"])),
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
