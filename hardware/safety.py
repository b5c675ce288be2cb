"""The stage's safety: the limits it holds every command to and the causes it stops for.

Every command is clipped to the pusher's speed limit and to the acceleration limit against the
previous command over the control period. The stage stops, latched, with the reason recorded,
when: a pose or a wanted command is not a finite number; the pusher or the block is outside
the workspace, or the next command would take the pusher outside it; the newest pose is older
than `pose_age_max_s`; `solve_failures_max` solves in a row failed; `deadline_misses_max`
periods in a row missed their deadline; the rig reports it stopped; the operator interrupts
(Ctrl-C). After a stop only zero commands are sent.
"""
from __future__ import annotations

import numpy as np
from pydantic import Field, model_validator

from common.schema import Strict


class SafetyLimits(Strict):
    """Workspace (m, world frame: [x_min, x_max], [y_min, y_max]) for the pusher and the block,
    the pusher's speed (m/s) and acceleration (m/s^2), the oldest pose acted on (s), and the
    failures and misses in a row that stop the trial."""

    workspace_x_m: tuple[float, float]
    workspace_y_m: tuple[float, float]
    speed_max_mps: float = Field(0.2, gt=0)
    accel_max_mps2: float = Field(1.0, gt=0)
    pose_age_max_s: float = Field(0.25, gt=0)
    solve_failures_max: int = Field(5, gt=0)
    deadline_misses_max: int = Field(5, gt=0)

    @model_validator(mode="after")
    def _ordered(self):
        for key in ("workspace_x_m", "workspace_y_m"):
            low, high = getattr(self, key)
            if not low < high:
                raise ValueError(f"{key}: [{low}, {high}] is inverted or empty; expected "
                                 f"[min, max] with min < max (m)")
        return self


class Safety:
    """The limits' state over one trial; `reason` is None until a stop."""

    def __init__(self, limits: SafetyLimits):
        self.limits = limits
        self.reason: str | None = None
        self.failures = self.misses = 0
        self.clipped = 0
        self._last = np.zeros(2)

    def stop(self, reason: str) -> None:
        if self.reason is None:
            self.reason = reason

    def inside(self, xy: np.ndarray) -> bool:
        (x0, x1), (y0, y1) = self.limits.workspace_x_m, self.limits.workspace_y_m
        return bool(x0 <= xy[0] <= x1 and y0 <= xy[1] <= y1)

    def check_poses(self, block_xy: np.ndarray, pusher_xy: np.ndarray, age_s: float) -> None:
        if not (np.all(np.isfinite(block_xy)) and np.all(np.isfinite(pusher_xy))):
            self.stop("pose: not a finite number")
        if not self.inside(block_xy):
            self.stop(f"workspace: the block at ({block_xy[0]:.3f}, {block_xy[1]:.3f}) m")
        if not self.inside(pusher_xy):
            self.stop(f"workspace: the pusher at ({pusher_xy[0]:.3f}, {pusher_xy[1]:.3f}) m")
        if age_s > self.limits.pose_age_max_s:
            self.stop(f"stale pose: {age_s:.3f} s old > {self.limits.pose_age_max_s} s")

    def count_solve(self, ok: bool) -> None:
        self.failures = 0 if ok else self.failures + 1
        if self.failures >= self.limits.solve_failures_max:
            self.stop(f"solver: {self.failures} failed solves in a row")

    def count_deadline(self, met: bool) -> None:
        self.misses = 0 if met else self.misses + 1
        if self.misses >= self.limits.deadline_misses_max:
            self.stop(f"deadline: {self.misses} missed in a row")

    def shape(self, v: np.ndarray, pusher_xy: np.ndarray, period_s: float) -> np.ndarray:
        """The command to send for wanted velocity v (m/s): zero once stopped, else clipped to
        the speed and acceleration limits; a command leaving the workspace within the period
        stops the trial."""
        if self.reason is None and not np.all(np.isfinite(v)):
            self.stop("command: not a finite number")
        if self.reason is None:
            lim = self.limits
            want = np.asarray(v, float)
            out = clip_norm(want, lim.speed_max_mps)
            out = self._last + clip_norm(out - self._last, lim.accel_max_mps2 * period_s)
            self.clipped += int(not np.allclose(out, want))
            if not self.inside(np.asarray(pusher_xy) + out * period_s):
                self.stop("workspace: the command would leave it")
        if self.reason is not None:
            out = np.zeros(2)
        self._last = out
        return out


def clip_norm(v: np.ndarray, limit: float) -> np.ndarray:
    """v scaled down to norm `limit` if it is longer."""
    n = float(np.hypot(*v))
    return v * (limit / n) if n > limit else v
