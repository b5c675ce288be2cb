"""The pusher's way to the pushed face and away from the block, planned in the block's frame
(m; the block a square of half side `half` about its centre, the pushed face at x = -half, the
pusher a disc of radius `radius` given by its centre).

A pusher in front of the pushed face (its disc within the face's ends), or more than 1.25
`standoff` behind the face's plane, goes straight to the standoff point in front of the face's
centre. From anywhere else it goes round the block through waypoints 1.5 `standoff` clear of
it (further out than the standoff point, so the leg to it from the rear corner stays more than
the standoff in front of the face): from beside the block to the rear corner on its side, from
ahead of the block first level with a side, from close to the block (touching a side or the
front) first straight out from the nearest face, from off the pushed face's end straight back.
Every leg has both ends in one half-plane clear of the block, so none crosses it.
"""
from __future__ import annotations

import numpy as np


def standoff_point(half: float, radius: float, standoff: float) -> np.ndarray:
    """The pusher centre's point `standoff` in front of the pushed face's centre."""
    return np.array([-(half + radius + standoff), 0.0])


def next_waypoint(p: np.ndarray, half: float, radius: float, standoff: float) -> np.ndarray:
    """Where the pusher centre at p = (bx, by) heads next on its way to the standoff point."""
    clear = half + radius + 1.5 * standoff  # the waypoints' offset from the block's centre lines
    behind = half + radius + 1.25 * standoff
    near = half + radius + 0.5 * standoff   # inside this square the pusher is close to the block
    bx, by = float(p[0]), float(p[1])
    side = 1.0 if by >= 0.0 else -1.0
    if bx <= -behind or (bx <= -near and abs(by) <= half + radius):  # behind the pushed face
        return standoff_point(half, radius, standoff)
    if abs(by) >= near:                    # beside the block: to the rear corner of that side
        return np.array([-clear, side * clear])
    if bx >= near:                         # ahead of the block: level with a side first
        return np.array([bx, side * clear])
    if abs(bx) >= abs(by) or (bx < 0.0 and abs(by) > half + radius):
        # close to the front or the pushed face, or off the pushed face's end beside the block:
        # straight out along the block's x (clear of it: the disc is beyond a side or a face)
        return np.array([np.sign(bx) * clear, by])
    return np.array([bx, side * clear])    # close to a side: straight out from it


def away(p: np.ndarray, half: float) -> np.ndarray:
    """The unit direction straight away from the block at the pusher centre p: from the
    block's nearest point to p (the pushed face's normal, -x, for a centre on or in the
    block)."""
    d = np.asarray(p, float) - np.clip(p, -half, half)
    n = float(np.hypot(*d))
    return d / n if n > 0.0 else np.array([-1.0, 0.0])
