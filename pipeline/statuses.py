"""Row statuses that are no result of their trial, so the next run recomputes them and the
report leaves them out of every statistic, and the statuses that say a wall-clock limit
decided a trial (a module of its own: the task kinds, the sandbox, the store, the report and
the diff all read it)."""
from __future__ import annotations

import math
from typing import Mapping

MACHINE = "machine"  # the machine's doing: killed from outside the trial, or starved of CPU
INTERRUPTED = "interrupted"  # stopped by Ctrl-C
RETRIED = (MACHINE, INTERRUPTED)
MIN_CPU_SHARE = 0.5  # a compute-bound trial with less CPU than this share of its wall was starved


def starved_rows(table):
    """The rows of a results table (a DataFrame) whose times were measured starved of CPU:
    `cpu_share` below MIN_CPU_SHARE (rows without one, from before the column, are not)."""
    share = table["cpu_share"] if "cpu_share" in table else table.trial * float("nan")
    return table[share.astype(float) < MIN_CPU_SHARE]

# solver statuses that say a wall-clock limit stopped the solve
TIME_LIMIT_STATUSES = ("timeout", "Maximum_WallTime_Exceeded", "timelimit", "kTimeLimit",
                       "time limit")


def cut_by_wall_clock(row: Mapping) -> bool:
    """Whether a wall-clock limit decided this trial: the sandbox's timeout, a solver stopped
    by its time limit, or an episode with solves cut by one."""
    status = str(row.get("status", ""))
    if any(s in status for s in TIME_LIMIT_STATUSES):
        return True
    for col in ("time_limited_count", "solver_time_limited"):
        value = row.get(col)
        try:
            if value is not None and not math.isnan(float(value)) and float(value) > 0:
                return True
        except (TypeError, ValueError):
            continue
    return False
