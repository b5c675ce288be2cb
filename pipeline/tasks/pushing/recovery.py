"""Recovery after a push (hardware trials, paper Fig. 6): how long the block takes to come back
within a band of the reference and stay there (s, m)."""
from __future__ import annotations

import numpy as np


def recoveries(truth: dict, times: np.ndarray, err: np.ndarray, band: float,
                hold_s: float = 0.5) -> list[float]:
    """Seconds from each push until the block is within `band` of the reference and stays
    there for `hold_s`, looked for before the next push (0 if it never left; the time to the
    next push or the end if it never settled; NaN for a push outside the tracked window), one
    per scripted push in order. A later excursion unrelated to the push does not count
    against it."""
    pushes = np.atleast_2d(truth["pushes"]).reshape(-1, 5)[:, 0]
    out = []
    for i, push in enumerate(pushes):
        end = pushes[i + 1] if i + 1 < len(pushes) else np.inf
        w = (times >= push) & (times < end)
        t, e = times[w], err[w]
        if not t.size:
            out.append(float("nan"))
            continue
        outside = np.r_[0, np.cumsum(e > band)]  # outside[j] = samples out before j
        stop = np.searchsorted(t, t + hold_s)    # the first sample past each one's hold
        settled = (outside[stop] - outside[np.arange(t.size)] == 0) & (t + hold_s <= t[-1])
        out.append(float(t[np.argmax(settled)] - push) if settled.any()
                   else float(t[-1] - push))
    return out


def per_push_text(values: list[float]) -> str:
    """One value a push, in the order of the pushes (s, 3 decimals; 'nan' for a push the
    trial did not reach)."""
    return " ".join("nan" if not np.isfinite(v) else f"{v:.3f}" for v in values)
