"""Executing pusher commands on a plant, and reading friction modes from slip.

Shared by the planning task (plans rolled out on the exact plant) and the closed-loop MPC task
(one command per control period, on the exact plant or MuJoCo; `make_plant`). A step's mode is 'separate' if the pusher left the face for most of it, else
it is read from the mean slip over the step with the same threshold as a plan's modes, so
sticking on the cone's edge is not called sliding for a slip of micrometres.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from formulations.pusher_slider.model import SliderParams
from formulations.pusher_slider.plant import (SEPARATE, SLIDE_LEFT, SLIDE_RIGHT, STICK,
                                              ExactPlant, dominant_mode)


def slip_modes(dpy: np.ndarray, slip_threshold: float) -> np.ndarray:
    """Friction mode per step from a face velocity dpy (m/s): sliding only above the threshold."""
    return np.where(dpy > slip_threshold, SLIDE_LEFT, np.where(dpy < -slip_threshold,
                                                               SLIDE_RIGHT, STICK))


def execute_step(plant: ExactPlant, x: np.ndarray, gap: float, v_world: np.ndarray,
                 duration: float, slip_threshold: float) -> tuple[np.ndarray, float, int]:
    """Hold the world-frame pusher velocity for `duration` s: (next state, gap, mode taken)."""
    x_next, gap, sub = plant.step(x, gap, v_world, duration)
    if dominant_mode(sub) == SEPARATE:
        return x_next, gap, SEPARATE
    slip = (x_next[3] - x[3]) / duration
    return x_next, gap, int(slip_modes(np.array([slip]), slip_threshold)[0])


class MotionConePlant:
    """The exact plant with its state: the closed-loop interface MuJoCo's plant shares."""

    def __init__(self, params: SliderParams, substep_s: float, x0: np.ndarray,
                 slip_threshold: float):
        self.plant = ExactPlant(params, substep_s)
        self.state, self.gap, self.slip_threshold = np.asarray(x0, float), 0.0, slip_threshold

    def describe(self) -> dict[str, float]:
        """Figures of this plant for the trial's row: its limit-surface ratio c (m)."""
        return {"plant_limit_surface_c_m": self.plant.params.c}

    def step(self, v_world: np.ndarray, duration: float) -> tuple[np.ndarray, int]:
        """Hold the world-frame pusher velocity (m/s) for `duration` s: (state, mode taken)."""
        self.state, self.gap, mode = execute_step(self.plant, self.state, self.gap, v_world,
                                                  duration, self.slip_threshold)
        return self.state, mode


def make_plant(cfg, params: SliderParams, x0: np.ndarray, slip_threshold: float):
    """The plant an episode's YAML names (`plant.kind`), started at x0 = [x, y, theta, py]."""
    if cfg.kind == "motion_cone":
        if cfg.limit_surface_c_m is not None:
            params = replace(params, c_m=cfg.limit_surface_c_m)
        return MotionConePlant(params, cfg.substep_s, x0, slip_threshold)
    from formulations.pusher_slider.mujoco_plant import MujocoPlantParams, MujocoPushingPlant
    return MujocoPushingPlant(params, MujocoPlantParams(**cfg.model_dump(exclude={"kind"})), x0)
