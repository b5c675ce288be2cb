"""The interface every plant offers, simulated or real, so a controller cannot tell them apart.

- `command(v_world)`: the pusher velocity (world frame, m/s) to hold until the next command;
- `advance(duration_s)`: let the plant run: a simulator integrates that long at once, a rig
  runs on its own clock and this waits;
- `measurement()`: the latest time-stamped measurement (plant clock, s);
- `reset(state)`: simulators only (a rig cannot be put in a state);
- `describe()`: figures of the plant for the trial's row (provenance).
"""
from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Measurement:
    """State [x, y, theta, py] (m, m, rad, m; world frame, py along the pushed face) captured
    at `time_s` on the plant's clock, and the contact mode over the last interval where the
    plant knows it (simulators), else None."""

    time_s: float
    state: np.ndarray
    mode: int | None


class SimulatedPlant(ABC):
    """A plant that steps synchronously behind the interface: `advance` integrates the held
    command over the duration (`_step`), and the measurement is exact and immediate."""

    def __init__(self) -> None:
        self._time = 0.0
        self._command = np.zeros(2)
        self._last: Measurement | None = None

    def command(self, v_world: np.ndarray) -> None:
        self._command = np.asarray(v_world, float)

    def advance(self, duration_s: float) -> None:
        state, mode = self._step(self._command, duration_s)
        self._time += duration_s
        self._last = Measurement(self._time, state, mode)

    def measurement(self) -> Measurement:
        if self._last is None:  # after a start or reset: the state as the plant reads it
            self._last = Measurement(self._time, self._state(), None)
        return self._last

    def reset(self, state: np.ndarray) -> None:
        self._reset(np.asarray(state, float))
        self._command = np.zeros(2)
        self._last = None

    @abstractmethod
    def _step(self, v_world: np.ndarray, duration_s: float) -> tuple[np.ndarray, int]:
        """Hold v_world for duration_s: (state after, contact mode taken)."""

    @abstractmethod
    def _state(self) -> np.ndarray:
        """The current state, as a measurement would read it."""

    @abstractmethod
    def _reset(self, state: np.ndarray) -> None:
        """Put the simulation in `state`, at rest."""

    @abstractmethod
    def describe(self) -> dict[str, float]:
        """Figures of the plant for the trial's row."""
