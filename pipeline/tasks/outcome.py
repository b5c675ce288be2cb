"""What a task returns for one trial: the row's metrics and the trajectories to record."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class TrialOutcome:
    """`metrics` become row columns (must include success and failure_reason); `trajectories`
    are arrays for the recording (time along the last axis)."""

    metrics: dict
    trajectories: dict[str, np.ndarray] = field(default_factory=dict)
    solver_log: str = ""
