"""Compare a fresh run with the shipped reference results, condition by condition."""
from __future__ import annotations

from pathlib import Path

import pandas as pd

from pipeline.config import Experiment
from pipeline.report import condition_table
from pipeline.store import load_table

COMPARED = ("trials", "success_rate", "time_median_s", "time_sgm_all_s", "iterations_median")


def diff_tables(exp: Experiment, fresh_dir: Path, reference_dir: Path) -> str:
    """A Markdown table of fresh vs reference statistics per condition: the generic ones and the
    means of the experiment's task metrics (tracking errors, mode agreement, ...)."""
    fresh = condition_table(load_table(fresh_dir), exp).set_index("condition")
    ref = condition_table(load_table(reference_dir), exp).set_index("condition")
    compared = list(COMPARED) + [f"{m}_mean" for m in exp.report.metrics]
    lines = [f"fresh: {fresh_dir}  vs  reference: {reference_dir}", "",
             "| condition | " + " | ".join(f"{c} (fresh / ref)" for c in compared) + " |",
             "|---|" + "---|" * len(compared)]
    for name in dict.fromkeys(list(ref.index) + list(fresh.index)):
        cells = []
        for c in compared:
            f = fresh[c].get(name, float("nan")) if name in fresh.index else float("nan")
            r = ref[c].get(name, float("nan")) if name in ref.index else float("nan")
            cells.append(f"{f:.4g} / {r:.4g}" if not (pd.isna(f) and pd.isna(r)) else "-")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)
