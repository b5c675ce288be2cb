"""Task kinds: each module offers `sample(task, rng) -> dict` and
`run(condition, sample, time_limit_s) -> TrialOutcome`."""
from __future__ import annotations

from types import ModuleType


def task_module(kind: str) -> ModuleType:
    """The module implementing task `kind`."""
    if kind == "qs_planning":
        from pipeline.tasks import qs_planning as mod
    elif kind == "qs_mpc":
        from pipeline.tasks import qs_mpc as mod
    elif kind == "probe":
        from pipeline.tasks import probe as mod
    else:
        raise KeyError(f"no task module for kind {kind!r}")
    return mod
