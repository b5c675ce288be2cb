"""The time base every stamp of the rig protocol is on: the rig's clock.

tau = origin + scale (t_host - origin), with t_host the host's CLOCK_REALTIME (time.time(),
the clock ROS 2 stamps with) and `scale` the rig's time scale: 1 on a real rig (tau is ROS
time), below 1 for a simulated rig slowed down for a slow machine (every duration on the rig,
the control period and the deadlines included, then lasts 1/scale longer on the host). The
stage and a simulated rig on the same host share t_host and agree on origin and scale; the
dry run measures what is left (the offset to a real rig's clock on another machine).
"""
from __future__ import annotations

import time


class RigClock:
    """The rig's clock read from the host's (s)."""

    def __init__(self, scale: float = 1.0, origin: float | None = None):
        if scale <= 0:
            raise ValueError(f"time_scale must be positive, not {scale}")
        self.scale = float(scale)
        self.origin = time.time() if origin is None else float(origin)

    def now(self) -> float:
        return self.origin + self.scale * (time.time() - self.origin)

    def host_duration(self, rig_s: float) -> float:
        """How long `rig_s` seconds of rig time last on the host."""
        return rig_s / self.scale

    def sleep_until(self, tau: float) -> None:
        """Block until the rig's clock reads `tau` (returns at once if it is past)."""
        left = self.host_duration(tau - self.now())
        if left > 0:
            time.sleep(left)
