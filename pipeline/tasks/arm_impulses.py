"""Whether each step's contact force is one the step can deliver: a Table 1 plan's impulse
consistency (a metric beside the plan checks, not part of success).

A plan's force at knot k acts over the step from knot k-1 to k (a pair's gap is read as linear
in time over the step). While a pair carries more than `success.force_tol_n` over a step:

- it is in contact (gap within `success.contact_tol_m`) for at least `contact_fraction_min`
  of the step: a force across a gap that closes only at the step's end is allowed by the
  discretisation, not by a rigid tip;
- the box's point at the pair leaves along the push no faster than the tip follows it:
  n . (v_point - v_tip) <= `separation_speed_tol_mps` at the step's end, with n the face's
  inward normal, v_point the box's planned velocity at the pair's point and v_tip the tip's
  (world frame, m/s): under backward Euler, whose positions move at the end knot's velocity
  over the step, the tip's displacement over the step divided by h; under the trapezoidal
  rule (formulation.position_update), whose displacement is the mean of the two knots'
  velocities, the tip's velocity at the end knot (geo['separation']), so that a box that
  leaves at twice the tip's mean speed (an elastic throw the rule allows) is named.
"""
from __future__ import annotations

import numpy as np
from pydantic import Field

from common.schema import Strict


class ImpulseCheck(Strict):
    """The check's two tolerances (see the module's docstring)."""

    contact_fraction_min: float = Field(0.5, gt=0, le=1, description=(
        "the least fraction of a force-carrying step the pair must be in contact"))
    separation_speed_tol_mps: float = Field(0.02, gt=0, description=(
        "the fastest the box's point may leave the tip along the push at a force-carrying "
        "step's end, m/s"))


def contact_fraction(gap_start: np.ndarray, gap_end: np.ndarray, tol: float) -> np.ndarray:
    """The fraction of a step in which a gap, linear from `gap_start` to `gap_end` (m), is
    within `tol` (m)."""
    a, b = np.asarray(gap_start, float) - tol, np.asarray(gap_end, float) - tol
    crossing = np.divide(-a, b - a, out=np.zeros_like(a), where=(b - a) != 0)
    return np.where((a <= 0) & (b <= 0), 1.0,
                    np.where((a > 0) & (b > 0), 0.0,
                             np.where(a > 0, 1.0 - crossing, crossing)))


def point_velocity(traj: dict, geo: dict, rotation: bool) -> np.ndarray:
    """The box's planned velocity at each pair's point at knots 1..N, (N, 3, P) m/s: its
    translation's, or on the hinge its angular velocity about the vertical through its
    centre."""
    points = geo["pair_point"][1:]                                          # (N, 3, P)
    if not rotation:
        v = np.c_[traj["v_box"][:, 1:].T, np.zeros(points.shape[0])]     # (N, 3)
        return np.repeat(v[:, :, None], points.shape[2], axis=2)
    omega = traj["v_box"][0, 1:]                                           # (N,)
    r = points - geo["box_centre"][1:, :, None]
    return np.stack([-omega[:, None] * r[:, 1], omega[:, None] * r[:, 0],
                     np.zeros_like(r[:, 0])], axis=1)


def impulse_metrics(check: ImpulseCheck, success, h: float, traj: dict, geo: dict,
                    pair_faces: list[str], rotation: bool,
                    position_update: str = "backward_euler") -> dict:
    """The plan's least contact fraction and largest separation speed over its force-carrying
    pair-steps (1 and 0 when no pair carries force), whether both hold, and the worst
    violation (its step, pair, fraction and speeds) as text."""
    n_pairs = len(pair_faces)
    fn = np.array([traj[f"fn_{c}"] for c in range(n_pairs)])                 # (P, N)
    ft = np.array([traj[f"ft_{c}"] for c in range(n_pairs)])                 # (P, 2, N)
    carrying = np.sqrt(fn ** 2 + (ft ** 2).sum(axis=1)) > success.force_tol_n
    phi = geo["phi"]                                                         # (P, N + 1)
    fraction = contact_fraction(phi[:, :-1], phi[:, 1:], success.contact_tol_m)
    tip = geo["skeleton"][:, :, -1]                                          # (N + 1, 3)
    v_tip = np.diff(tip, axis=0) / h                                         # (N, 3)
    normal = geo["pair_normal"][1:]                                          # (N, 3, P)
    box_along = np.einsum("nip,nip->pn", normal, point_velocity(traj, geo, rotation))
    tip_along = (np.einsum("nip,ni->pn", normal, v_tip) if position_update == "backward_euler"
                 else box_along - geo["separation"][:, 1:])                  # (P, N)
    leave = box_along - tip_along
    bad = carrying & ((fraction < check.contact_fraction_min)
                      | (leave > check.separation_speed_tol_mps))
    out = {"impulse_contact_fraction_min": float(fraction[carrying].min(initial=1.0)),
           "impulse_separation_speed_max_mps": float(leave[carrying].max(initial=0.0)),
           "impulse_consistent": not bad.any(), "impulse_violation": ""}
    if bad.any():
        worst = np.where(bad, (1.0 - fraction) + np.maximum(leave, 0.0), -np.inf)
        c, k = np.unravel_index(np.argmax(worst), worst.shape)
        along = float(tip_along[c, k])
        out["impulse_violation"] = (
            f"pair {c} ({pair_faces[c]} face), step {k}-{k + 1}: {float(np.hypot(fn[c, k], np.hypot(*ft[c, :, k]))):.3g} N "
            f"in contact {100 * fraction[c, k]:.0f}% of the step (gap {phi[c, k]:.3g} m at its "
            f"start); the box's point leaves at {leave[c, k] + along:.3g} m/s along the push, "
            f"the tip follows at {along:.3g} m/s")
    return out
