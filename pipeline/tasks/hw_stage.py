"""A hardware condition's stage (hardware.stage): the receding-horizon controller of the
simulated episodes (pipeline.controller) with the condition's formulation and solver, tracking
its reference, on a rig's link and clock (a trial's, a dry run's or a replay's)."""
from __future__ import annotations

import threading

import numpy as np

from hardware.stage import Stage
from pipeline.controller import RecedingHorizonController
from pipeline.tasks.pushing.targets import duration, reference


def _controller(condition) -> RecedingHorizonController:
    task = condition.task
    n, h = task.horizon.n, task.horizon.h

    def u_nominal(t: float) -> np.ndarray:
        u = reference(task.reference, t + h * np.arange(n), task.slider)[1]
        return u if task.initial_control == "feasible" else np.zeros_like(u)
    bound = np.array([np.inf, np.inf, np.inf, task.limits.py_max])
    return RecedingHorizonController(condition.formulation, task, condition.solver, u_nominal,
                                     -bound, bound, initial_solver=condition.initial_solver)


def start_pose(task) -> np.ndarray:
    """The block's pose (x, y, theta; world frame, m, rad) at the reference's start."""
    return reference(task.reference, np.array([0.0]), task.slider)[0][:3, 0]


def make_stage(condition, link, clock, limit_solves: bool = True,
               interrupted: threading.Event | None = None, on_step=None) -> Stage:
    """The condition's stage on `link` and `clock` (a rig's, or a replay's)."""
    task = condition.task
    return Stage(task.stage, _controller(condition),
                 lambda t: reference(task.reference, t, task.slider), duration(task.reference),
                 task.slider, task.rig.pusher_radius_m, link, clock,
                 limit_solves=limit_solves, interrupted=interrupted, on_step=on_step)
