"""Parameters of the pushing problem that its formulations (NLP, MIQP) share: input and state
limits, tracking weights and the horizon. A pushing task's config holds them beside the
slider's `SliderParams`; formulations read them from there."""
from __future__ import annotations

from typing import Protocol

from pydantic import Field

from formulations.pusher_slider.model import SliderParams
from common.schema import Strict


class PushingLimits(Strict):
    """Input and state bounds: fn in [0, fn_max] N, |dpy| <= dpy_max m/s, |py| <= py_max m."""

    fn_max: float = Field(1.0, gt=0, description="N")
    dpy_max: float = Field(0.1, gt=0, description="m/s")
    py_max: float = Field(0.045, gt=0, description="m")


class TrackingWeights(Strict):
    """Diagonal weights of (9a): Q, Q_N on [x, y, theta, py], R on [fn, ft, dpy]."""

    q: tuple[float, float, float, float]
    q_n: tuple[float, float, float, float]
    r: tuple[float, float, float]


class Horizon(Strict):
    """N steps of h seconds."""

    n: int = Field(35, gt=0)
    h: float = Field(0.1, gt=0, description="s")


class PushingProblem(Protocol):
    """What a pushing formulation reads from its task's config."""

    slider: SliderParams
    limits: PushingLimits
    weights: TrackingWeights
    horizon: Horizon


def check_contact_limit(task: PushingProblem) -> None:
    """The contact-point limit lies on the pushed face: py_max <= side / 2."""
    if task.limits.py_max > 0.5 * task.slider.side:
        raise ValueError(f"limits.py_max ({task.limits.py_max} m) exceeds half of slider.side "
                         f"({task.slider.side} m): the contact point must lie on the face")
