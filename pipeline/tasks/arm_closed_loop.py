"""Closed-loop execution of an arm plan in MuJoCo (`task.replay.closed_loop`): the plan is
tracked as in the open-loop replay (the same plant, task.replay.plant), and every
`every_knots` knots the NLP is re-solved from the measured state over the knots that remain (a
shrinking horizon: the same formulation, goal and last knot time), started from the current
plan's remaining knots with the measured state at its first; a re-plan that the solver does not
solve (or, with `accept: checked`, whose plan fails the task's plan checks; with
`checked_after_first_step`, fails them from its second knot on) leaves the current plan in
force. The simulation waits while the solver runs; each
re-plan's solve time is reported beside the budget a real arm would give it, the time between
re-plans (every_knots * h).

Columns: `closed_loop_success` and `closed_loop_final_error` (m or rad from the goal at the
plan's last knot time, judged by the replay's tolerances), `closed_loop_past_goal` (the box
ended beyond the goal along its way from the start: a push can speed the box up, not brake
it), `closed_loop_replans` (solves
started), `closed_loop_replans_failed` (not solved: the plan kept), `closed_loop_replans_cut`
(re-plans left out because the trial's own time limit was near), `closed_loop_replans_rejected`
(solved, but failing the plan checks the `accept` rule applies) and `closed_loop_rejections`
(the checks those re-plans failed, with how many failed each, commonest first: 'final_error 9,
slack 2'; a re-plan can fail several), the re-plans' solve time
median and max (s) and `closed_loop_replans_in_budget` (the share solved within the budget).
In the translation task the box leaves the arm's reach once it is thrown, so feedback can
correct the push only until the release: `until_release` stops re-planning at the release knot
of the plan in force (the knot after its last step with a force), and
`closed_loop_replans_after_release` counts the re-plans made at or after it otherwise.
"""
from __future__ import annotations

import time
from collections import Counter
from typing import Callable, Literal

import numpy as np
from pydantic import Field

from common.schema import Strict
from formulations.arm.cito import ArmHorizon, build, plan
from pipeline.tasks.arm_execution import release_knot
from plants.registry import PLANTS
from solvers.registry import get_solver


class ClosedLoop(Strict):
    """When to re-plan and how long a re-plan may take."""

    every_knots: int = Field(gt=0, description="re-plan every this many knots")
    min_knots: int = Field(2, gt=0, description="no re-plan with fewer knots left")
    until_release: bool = Field(False, description=(
        "no re-plan from the release knot of the plan in force on"))
    accept: Literal["solved", "checked", "checked_after_first_step"] = Field("solved", description=(
        "which re-plans replace the plan in force: those the solver solves, only those whose "
        "plans also pass the task's plan checks (slacks, phantom forces, Coulomb's law, the "
        "goal reached), or only those that pass them from the plan's second knot on (its first "
        "step leaves the measured state, which the re-plan cannot change)"))
    replan_time_limit_s: float = Field(gt=0, description="the solver's limit per re-plan (s)")
    margin_s: float = Field(10.0, ge=0, description=(
        "no re-plan once the trial's own time limit is nearer than this plus the re-plan's "
        "limit (s): the row is kept rather than cut by the sandbox"))


def remaining_guess(problem, solution: np.ndarray, from_knot: int,
                    state: np.ndarray) -> dict[str, np.ndarray]:
    """The solution's variables from knot `from_knot` on (states at knots from_knot..N, every
    stage variable of stages from_knot..N-1, however many times a stage repeats it), the state
    at the first replaced by `state`: the guess of the problem over the remaining knots."""
    n, w = problem.meta["n"], np.asarray(solution, float)
    values = {}
    for name, cols in problem.var_columns.items():
        occurrences = cols.shape[1]
        if occurrences == n + 1:
            start = from_knot
        elif occurrences % n == 0:
            start = from_knot * (occurrences // n)
        else:
            raise ValueError(f"variable {name!r}: {occurrences} occurrences, neither a knot's "
                             f"({n + 1}) nor a multiple of the {n} stages")
        values[name] = w[cols[:, start:]]
    values["x"][:, 0] = state
    return values


def past_goal(start: np.ndarray, end: np.ndarray, goal: np.ndarray) -> bool:
    """The box's pose `end` lies beyond `goal` along its way from `start` (m or rad)."""
    return bool((end - goal) @ (goal - start) > 0)


def after_first_step(trajectories: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """A plan's trajectories from its second knot on: every array's last axis runs over the
    knots (N+1) or the stages (N), and loses its first entry."""
    return {name: np.asarray(v)[..., 1:] for name, v in trajectories.items()}


def closed_loop(task, condition, problem, solution: np.ndarray, x_init: np.ndarray,
                goal: np.ndarray, deadline: float,
                plan_checks: Callable[[dict, object], dict[str, str]]) -> tuple[dict, np.ndarray]:
    """Track the plan (`problem`'s `solution`) in MuJoCo and re-plan along the way (see the
    module's docstring); `deadline` is the trial's own limit on time.monotonic(),
    `plan_checks(trajectories, result)` the task's checks a re-plan's plan fails, by name.
    Returns the row's columns, the states at the knots (nx, N+1) and the tip's mean force on
    the box over each step (3, N; N, world frame)."""
    cl, params = task.replay.closed_loop, task.replay.plant
    form, settings = condition.formulation, condition.solver
    solver = get_solver(settings.name)
    n, h = task.horizon.n, task.horizon.h
    plant = PLANTS.get(params.kind).make(params, task.scene, x_init)
    current, start = plan(problem, solution), 0          # the plan in force, its knot 0
    release = release_knot(current, len(task.scene.pairs), task.success.force_tol_n)
    times, failed, rejected, cut, after_release = [], 0, 0, 0, 0
    rejections = Counter()
    states, forces = [plant.state()], []
    for k in range(n):
        if k and k % cl.every_knots == 0 and n - k >= cl.min_knots and not (
                cl.until_release and k >= release):
            if time.monotonic() + cl.replan_time_limit_s + cl.margin_s > deadline:
                cut += 1
            else:
                x = plant.state()
                rest = build(form, task.scene, ArmHorizon(n=n - k, h=h), task.limits, x, goal)
                rest = rest.started_from(rest.encode(
                    remaining_guess(problem, solution, k - start, x)))
                res = solver.solve(rest, settings, cl.replan_time_limit_s)
                times.append(res.wall_time_s)
                after_release += k >= release
                candidate = plan(rest, res.solution) if res.success else None
                fails = {} if candidate is None or cl.accept == "solved" else plan_checks(
                    after_first_step(candidate) if cl.accept == "checked_after_first_step"
                    else candidate, res)
                if candidate is None:
                    failed += 1
                elif fails:
                    rejected += 1
                    rejections.update(fails.keys())
                else:
                    problem, solution, start, current = rest, res.solution, k, candidate
                    release = k + release_knot(current, len(task.scene.pairs),
                                               task.success.force_tol_n)
        i = k - start
        plant.track(current["q"][:, i + 1], current["v"][:, i + 1], current["tau"][:, i], h)
        states.append(plant.state())
        forces.append(plant.take_impulse() / h)
    x = np.array(states).T
    n_box = len(goal)
    err = float(np.linalg.norm(x[12:12 + n_box, -1] - goal))
    r = task.replay
    tol = r.angle_tol_rad if task.scene.motion == "rotation" else r.position_tol_m
    budget = cl.every_knots * h
    t = np.array(times)
    return {"closed_loop_success": bool(err <= tol), "closed_loop_final_error": err,
            "closed_loop_past_goal": past_goal(x[12:12 + n_box, 0], x[12:12 + n_box, -1], goal),
            "closed_loop_replans": len(times), "closed_loop_replans_failed": failed,
            "closed_loop_replans_rejected": rejected,
            "closed_loop_rejections": ", ".join(f"{name} {n}"
                                                for name, n in rejections.most_common()),
            "closed_loop_replans_cut": cut,
            "closed_loop_replans_after_release": after_release,
            "closed_loop_replan_time_median_s": float(np.median(t)) if t.size else np.nan,
            "closed_loop_replan_time_max_s": float(t.max()) if t.size else np.nan,
            "closed_loop_replans_in_budget": float((t <= budget).mean()) if t.size
            else np.nan}, x, np.array(forces).T


CLOSED_LOOP_METRICS = ("closed_loop_success", "closed_loop_final_error", "closed_loop_past_goal",
                       "closed_loop_replans",
                       "closed_loop_replans_failed", "closed_loop_replans_rejected",
                       "closed_loop_replans_cut",
                       "closed_loop_replans_after_release", "closed_loop_replan_time_median_s",
                       "closed_loop_replan_time_max_s", "closed_loop_replans_in_budget")
