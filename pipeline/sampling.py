"""Seeded sampling: trial i draws only from (experiment seed, i).

Every condition therefore sees the same samples (paired comparison), and one trial can be
re-run alone with the same sample.
"""
from __future__ import annotations

import numpy as np


def trial_rng(seed: int, trial: int) -> np.random.Generator:
    """The random generator of trial `trial` of an experiment with seed `seed`."""
    return np.random.default_rng([int(seed), int(trial)])
