"""What a task returns for one trial: the row's metrics and the trajectories to record."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


@dataclass
class TrialOutcome:
    """`metrics` become row columns (must include success and failure_reason); `trajectories`
    are arrays for the recording (time along the last axis); `attachments` are files the trial
    made, by suffix ('.mcap'), moved beside its recording."""

    metrics: dict
    trajectories: dict[str, np.ndarray] = field(default_factory=dict)
    solver_log: str = ""
    attachments: dict[str, Path] = field(default_factory=dict)


def solve_columns(res, reasons: list[str]) -> dict:
    """The row columns every planning trial reports about its solve (`res`, a SolveResult)
    and its verdict: success when no `reasons` (the failed checks' messages) remain."""
    return {"success": not reasons, "failure_reason": "; ".join(reasons), "status": res.status,
            "solver_success": res.success, "solver_time_s": res.solver_time_s,
            "solve_wall_time_s": res.wall_time_s,
            "build_time_s": res.extras.get("build_time_s", 0.0),
            "iterations": res.iterations, "objective": res.objective,
            "constraint_violation": res.constraint_violation}
