"""The stage's state estimate from the rig's measurements: the block's pose from the tracker, the
contact point py and the gap from the pusher's pose, predicted forward by the measurement's age.

State [x, y, theta, py] as the pusher-slider model defines it (m, m, rad, m; world frame, py the
pusher centre's coordinate along the pushed face, the face at x = -side/2 of the block frame).
"""
from __future__ import annotations

import math

import numpy as np

from formulations.pusher_slider.model import SliderParams, dynamics

PREDICTION_STEP_S = 0.005


class Estimator:
    """Keeps the block's heading continuous across readings and predicts the state forward
    with the controller's own motion model under the input being applied."""

    def __init__(self, params: SliderParams, pusher_radius_m: float):
        self.params, self.radius = params, pusher_radius_m
        self._theta: float | None = None

    def block_frame(self, block: np.ndarray, pusher_xy: np.ndarray) -> np.ndarray:
        """The pusher's centre in the block's frame (m)."""
        c, s = math.cos(block[2]), math.sin(block[2])
        d = np.asarray(pusher_xy, float) - block[:2]
        return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])

    def gap(self, block: np.ndarray, pusher_xy: np.ndarray) -> float:
        """Distance (m) from the pusher's surface to the pushed face, a segment of the block's
        side: in front of the face, to its plane (< 0: pressed in); beside it (|py| past the
        face's end), to the face's nearest end, so a pusher that slid off the face counts as
        out of contact even where it is level with the face's plane."""
        bx, by = self.block_frame(block, pusher_xy)
        half = 0.5 * self.params.side
        normal = -bx - half
        past_end = abs(by) - half
        if past_end <= 0.0:
            return float(normal - self.radius)
        return float(math.hypot(max(normal, 0.0), past_end) - self.radius)

    def on_face(self, block: np.ndarray, pusher_xy: np.ndarray) -> bool:
        """Whether the pusher is on the pushed face's side of the block with its disc
        reaching the face between its ends (|py| <= side/2 + radius): not beside the block,
        where it could touch only a side. (Its centre may read a little inside the face: the
        block's pose is older than the pusher's.)"""
        bx, by = self.block_frame(block, pusher_xy)
        return bool(bx < 0.0 and abs(by) <= 0.5 * self.params.side + self.radius)

    def state(self, block: np.ndarray, pusher_xy: np.ndarray) -> np.ndarray:
        """[x, y, theta, py] from a block pose [x, y, theta] and the pusher's position."""
        theta = float(block[2])
        if self._theta is not None:
            turn = theta - self._theta
            theta = self._theta + math.atan2(math.sin(turn), math.cos(turn))
        self._theta = theta
        pose = np.array([block[0], block[1], theta])
        return np.r_[pose, self.block_frame(pose, pusher_xy)[1]]

    def predict(self, x: np.ndarray, u: np.ndarray | None, age_s: float) -> np.ndarray:
        """x moved on by `age_s` seconds under input u (fn, ft, dpy) (held still without one)."""
        if u is None or age_s <= 0:
            return np.array(x, float)
        x = np.array(x, float)
        steps = max(1, math.ceil(age_s / PREDICTION_STEP_S))
        dt = age_s / steps
        for _ in range(steps):
            x = x + dt * np.array(dynamics(x, u, self.params, np))
        return x
