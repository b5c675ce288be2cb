"""Executing pusher commands on the exact plant, and reading friction modes from slip.

Shared by the planning task (plans rolled out) and the closed-loop MPC task (one command per
control period). A step's mode is 'separate' if the pusher left the face for most of it, else
it is read from the mean slip over the step with the same threshold as a plan's modes, so
sticking on the cone's edge is not called sliding for a slip of micrometres.
"""
from __future__ import annotations

import numpy as np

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
