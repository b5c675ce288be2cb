"""Quasi-static planning: push from rest at the origin to a random goal pose.

The planner gets only the straight-line desired state trajectory from start to goal and the
trivial static initial guess. Its plan is executed on the exact plant: the pusher follows the
planned tip positions, i.e. each step holds the world-frame chord velocity between two planned
tip positions for h seconds. Success needs the solver's success, the rollout's final pose
within tolerance of the goal and the friction law within tolerance at every knot.
"""
from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from formulations.pusher_slider.model import STICK, SliderParams, pusher_position_world, slip_modes
from formulations.pusher_slider.nlp import build as build_nlp
from formulations.pusher_slider.nlp import plan as nlp_plan
from formulations.pusher_slider.scene import (Horizon, PushingLimits, TrackingWeights,
                                              check_contact_limit)
from common.schema import Range, Strict
from pipeline.tasks.outcome import TrialOutcome, solve_columns
from pipeline.tasks.pushing.recording import record_pushing
from pipeline.tasks.registry import TASKS, TaskKind
from plants.exact_plant import ExactPlant, execute_step
from solvers.homotopy import solve_in_turn
from solvers.problems import NlpProblem
from solvers.registry import get_solver
from solvers.result import SolveResult
from solvers.settings import SolverSettings


class GoalRanges(Strict):
    """Uniform goal ranges relative to the start pose: x, y in m, theta in rad."""

    x: Range
    y: Range
    theta: Range


class PlanningSuccess(Strict):
    position_tol_m: float = Field(gt=0)
    orientation_tol_rad: float = Field(gt=0)
    friction_tol: float = Field(gt=0, description="N, largest friction-law violation allowed")
    slip_threshold: float = Field(1e-3, gt=0, description="m/s, |dpy| above this is sliding")


class QsPlanningTask(Strict):
    """Plan a push from rest to a random goal with a static initial guess; judge the plan by
    rolling it out on the exact plant."""

    kind: Literal["qs_planning"]
    slider: SliderParams = SliderParams()
    limits: PushingLimits = PushingLimits()
    weights: TrackingWeights
    horizon: Horizon = Horizon()
    goal: GoalRanges
    success: PlanningSuccess
    plant_substep_s: float = Field(0.005, gt=0)
    record: bool = True

    @model_validator(mode="after")
    def _consistent(self):
        check_contact_limit(self)
        return self


def sample(task, rng: np.random.Generator) -> dict:
    """Goal pose (m, m, rad) drawn uniformly from the task's ranges."""
    g = task.goal
    return {"goal_x": float(rng.uniform(g.x.low, g.x.high)),
            "goal_y": float(rng.uniform(g.y.low, g.y.high)),
            "goal_theta": float(rng.uniform(g.theta.low, g.theta.high))}


def solve_plan(build, friction, backend, settings: SolverSettings,
               time_limit_s: float) -> tuple[NlpProblem, SolveResult]:
    """Solve the planning NLP `build(friction)`; with a homotopy, at each width in turn, every
    solve from the previous solution (solvers.homotopy)."""
    widths = [*getattr(friction, "homotopy", ()), getattr(friction, "eps", None)]
    return solve_in_turn((build(friction if eps is None else friction.model_copy(
        update={"eps": eps})) for eps in widths), backend, settings, time_limit_s)


def plan_modes(u: np.ndarray, slip_threshold: float) -> np.ndarray:
    """Friction mode per knot implied by the plan's face velocity dpy (m/s)."""
    return slip_modes(u[2], slip_threshold)


def friction_violation(u: np.ndarray, mu: float, slip_threshold: float) -> np.ndarray:
    """Per-knot violation of Coulomb's law (N): outside the cone, or not on the edge that the
    slip direction demands (ft = +mu fn when dpy > 0, -mu fn when dpy < 0)."""
    fn, ft, dpy = u
    cone = np.maximum(np.abs(ft) - mu * fn, 0.0)
    edge = np.where(dpy > slip_threshold, np.maximum(mu * fn - ft, 0.0),
                    np.where(dpy < -slip_threshold, np.maximum(mu * fn + ft, 0.0), 0.0))
    return np.maximum(cone, edge)


def rollout(plant: ExactPlant, x_plan: np.ndarray, h: float, slip_threshold: float):
    """Execute a plan on the plant; returns states (4, N+1), gaps (N+1,), modes (N,)."""
    p = plant.params
    tips = np.array([pusher_position_world(x_plan[:, k], p, np) for k in range(x_plan.shape[1])])
    x = x_plan[:, 0].copy()
    gap = 0.0
    xs, gaps, modes = [x], [gap], []
    for k in range(x_plan.shape[1] - 1):
        x, gap, mode = execute_step(plant, x, gap, (tips[k + 1] - tips[k]) / h, h, slip_threshold)
        xs.append(x)
        gaps.append(gap)
        modes.append(mode)
    return np.array(xs).T, np.array(gaps), np.array(modes)


def planning_problem(condition, sample: dict):
    """(build(friction) -> NlpProblem, goal (4,), x_ref (4, N+1)) of a trial: from rest at the
    origin along the straight line to the goal, from the static guess."""
    task = condition.task
    x_init = np.zeros(4)
    goal = np.array([sample["goal_x"], sample["goal_y"], sample["goal_theta"], 0.0])
    x_ref = np.linspace(x_init, goal, task.horizon.n + 1).T
    return (lambda friction: build_nlp(condition.formulation, task, x_init, x_ref,
                                       friction=friction)), goal, x_ref


def run(condition, sample: dict, time_limit_s: float) -> TrialOutcome:
    task = condition.task
    params = task.slider
    n, h = task.horizon.n, task.horizon.h
    build, goal, x_ref = planning_problem(condition, sample)
    cfg = condition.solver
    problem, res = solve_plan(build, condition.formulation.friction, get_solver(cfg.name), cfg,
                              time_limit_s)
    planned_path = nlp_plan(problem, res.solution)
    x_plan, u_plan = planned_path["x"], planned_path["u"]

    thr = task.success.slip_threshold
    x_roll, gaps, plant_modes = rollout(ExactPlant(params, task.plant_substep_s), x_plan, h, thr)
    planned = plan_modes(u_plan, thr)
    viol = friction_violation(u_plan, params.mu_pusher, thr)
    pos_err = float(np.hypot(*(x_roll[:2, -1] - goal[:2])))
    ang_err = float(abs(np.arctan2(np.sin(x_roll[2, -1] - goal[2]), np.cos(x_roll[2, -1] - goal[2]))))
    plan_pos_err = float(np.hypot(*(x_plan[:2, -1] - goal[:2])))
    s = task.success
    checks = [(res.success, f"solver: {res.status}"),
              (pos_err <= s.position_tol_m, f"final position error {pos_err:.4f} m > {s.position_tol_m} m"),
              (ang_err <= s.orientation_tol_rad,
               f"final orientation error {ang_err:.4f} rad > {s.orientation_tol_rad} rad"),
              (viol.max() <= s.friction_tol,
               f"friction law violated by {viol.max():.2e} N > {s.friction_tol} N")]
    reasons = [msg for ok, msg in checks if not ok]
    metrics = {
        **solve_columns(res, reasons),
        "final_position_error_m": pos_err, "final_orientation_error_rad": ang_err,
        "plan_final_position_error_m": plan_pos_err,
        "friction_violation_max_n": float(viol.max()),
        "slip_power_min_w": float(np.min(u_plan[1] * u_plan[2])),
        "mode_agreement": float(np.mean(planned == plant_modes)),
        "sliding_knots_planned": int(np.sum(planned != STICK)),
        "separated_steps": int(np.sum(gaps[1:] > 1e-6)),
        **{f"solver_{k}": v for k, v in res.extras.items() if k != "build_time_s"},
    }
    t = np.arange(n + 1) * h
    trajectories = {"time_s": t, "x_ref": x_ref, "x_plan": x_plan, "u_plan": u_plan,
                    "x_rollout": x_roll, "mode_plan": planned, "mode_plant": plant_modes,
                    "slider_side_m": np.array(params.side)}
    return TrialOutcome(metrics=metrics, trajectories=trajectories)


METRICS = ("solver_success", "solve_wall_time_s", "build_time_s", "final_position_error_m",
           "final_orientation_error_rad", "plan_final_position_error_m",
           "friction_violation_max_n", "slip_power_min_w", "mode_agreement",
           "sliding_knots_planned", "separated_steps")

TASKS.register(TaskKind(name="qs_planning", config=QsPlanningTask,
                        formulations=frozenset({"qs_nlp"}), sample=sample, run=run,
                        metrics=METRICS, record=record_pushing, friction_homotopy=True,
                        compute_bound=True))
