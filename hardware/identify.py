"""The block's limit-surface ratio c (m) identified from a pushing trial's measured poses:

    python -m hardware.identify TRIAL.mcap [--side 0.1] [--pusher-radius 0.005]

In the ellipsoidal limit-surface model of the controllers (formulations.pusher_slider.model,
`slider.c_m`), a force on the face x = -a/2 at offset py moves the block with the body twist
(vx, vy, omega), block frame, for which omega c^2 = -py vx - (a/2) vy, whatever the force
within the face's cone or on its edge. From the tracker's block and pusher poses as the trial's
MCAP log holds them (what a real rig gives too), the block's twist is differenced over a window
of `window_s` seconds, the pusher is put at the block's stamps, and c^2 is the least-squares fit
sum(omega r) / sum(omega^2) over the samples where the pusher's disc touches the face, the
block moves and turns. A trial that never turns the block (a straight line) identifies nothing.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import NamedTuple

import numpy as np

from hardware.mcap_log import observed


TOUCH_M = 1.5e-3       # the disc's gap to the face below which it counts as touching (m)
MIN_SPEED_MPS = 5e-3   # the block's speed below which a sample is left out (m/s)
MIN_RATE_RAD_S = 0.05  # and its turning rate (rad/s)


class Fit(NamedTuple):
    c_m: float | None   # None: no sample turned the block
    samples: int        # samples the fit used
    touching: int       # samples with the pusher on the face and the block moving


def fit_c(t: np.ndarray, block: np.ndarray, pusher: np.ndarray, side_m: float,
          pusher_radius_m: float, window_s: float = 0.2) -> Fit:
    """c from block poses (3, n) [x m, y m, theta rad] at times t (s) and pusher centres (2, n)
    (m) at the same times, world frame."""
    t, block, pusher = np.asarray(t, float), np.asarray(block, float), np.asarray(pusher, float)
    theta = np.unwrap(block[2])
    k = max(1, int(round(0.5 * window_s / np.median(np.diff(t)))))
    lo, hi = np.arange(len(t)) - k, np.arange(len(t)) + k
    inside = (lo >= 0) & (hi < len(t))
    i, lo, hi = np.flatnonzero(inside), lo[inside], hi[inside]
    dt = t[hi] - t[lo]
    vx_w, vy_w = (block[0, hi] - block[0, lo]) / dt, (block[1, hi] - block[1, lo]) / dt
    omega = (theta[hi] - theta[lo]) / dt
    c, s = np.cos(theta[i]), np.sin(theta[i])
    vx, vy = c * vx_w + s * vy_w, -s * vx_w + c * vy_w
    rel = pusher[:, i] - block[:2, i]
    px, py = c * rel[0] + s * rel[1], -s * rel[0] + c * rel[1]
    half = 0.5 * side_m
    touching = (np.abs(px + half + pusher_radius_m) < TOUCH_M) & (np.abs(py) < half) & \
        (np.hypot(vx, vy) > MIN_SPEED_MPS)
    used = touching & (np.abs(omega) > MIN_RATE_RAD_S)
    if not used.any():
        return Fit(None, 0, int(touching.sum()))
    r = -py[used] * vx[used] - half * vy[used]
    c2 = float(np.sum(omega[used] * r) / np.sum(omega[used] ** 2))
    return Fit(float(np.sqrt(c2)) if c2 > 0 else None, int(used.sum()), int(touching.sum()))


def measured_poses(log: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The log's block poses (3, n) at their stamps t (n,) and the pusher's centres (2, n)
    interpolated at those stamps (world frame, s, m, rad), as a rig's trial is judged on."""
    seen = observed(log)
    if len(seen["t"]) < 3 or not np.all(np.isfinite(seen["pusher"])):
        raise ValueError(f"{log}: {len(seen['t'])} block poses and no pusher poses to match; "
                         "a fit needs a trial's worth")
    return seen["t"], seen["block"].T, seen["pusher"].T


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m hardware.identify",
                                 description=__doc__.split("\n")[0])
    ap.add_argument("logs", type=Path, nargs="+", help="trial MCAP logs")
    ap.add_argument("--side", type=float, default=0.1, help="the block's side (m)")
    ap.add_argument("--pusher-radius", type=float, default=0.005, help="m")
    ap.add_argument("--window", type=float, default=0.2, help="differencing window (s)")
    args = ap.parse_args(argv)
    for log in args.logs:
        fit = fit_c(*measured_poses(log), args.side, args.pusher_radius, args.window)
        c = f"{fit.c_m:.4f} m" if fit.c_m is not None else \
            "none (the block never turned)" if not fit.samples else "none (c^2 <= 0 fitted)"
        print(f"{log}: c = {c}, from {fit.samples} samples of {fit.touching} with the pusher "
              "on the face")
    return 0


if __name__ == "__main__":
    sys.exit(main())
