"""results/REPORT.md: every implemented table with the paper's figures beside ours.

Usage: python -m pipeline.summary EXPERIMENT.yaml [...]
"""
from __future__ import annotations

import sys

import numpy as np

from pipeline.cli import RESULTS
from pipeline.config import load_experiment
from pipeline.report import condition_table, results_only, task_kind_layout, write_report
from pipeline.setups import setups_layout
from pipeline.store import ResultsMissing, UnreadableResults, load_table

SHOWN = ("condition", "trials", "success_rate", "time_avg_s", "time_min_s", "time_max_s",
         "time_median_s", "time_sgm_all_s", "iterations_median")


def _cell(v) -> str:
    if isinstance(v, (float, np.floating)):
        return "" if np.isnan(v) else f"{v:.4g}"
    return str(v)


def section(yaml_path: str) -> list[str]:
    exp = load_experiment(yaml_path)
    out_dir = RESULTS / exp.name
    lines = [f"## {exp.name}", "", f"Definition: `{yaml_path}`. " + exp.description.strip(), ""]
    try:
        md, _ = write_report(exp, out_dir)
    except ResultsMissing:
        return lines + [f"Not run yet: `python -m pipeline run {yaml_path}`.", ""]
    except UnreadableResults as exc:
        print(f"error: {exc}", file=sys.stderr)
        return lines + [f"Not reported: {exc}", ""]
    rows = load_table(out_dir)
    table = condition_table(rows, exp)
    rows, _ = results_only(rows)
    paper_cols = [c for c in table.columns if c.startswith("paper_")]
    cols = list(SHOWN) + [f"{m}_mean" for m in exp.report.metrics] + paper_cols
    figures = [f for f in exp.report.figures if (RESULTS / f).exists()]
    lines += [f"Full table with statistics and provenance: [{md.relative_to(RESULTS)}]"
              f"({md.relative_to(RESULTS)}) (also `.csv`, `.tex`)." +
              "".join(f" Figure: [{f}]({f})." for f in figures), "",
              "| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for _, r in table.iterrows():
        lines.append("| " + " | ".join(_cell(r.get(c, "")) for c in cols) + " |")
    if exp.report.paper_note:
        lines += ["", f"Paper: {exp.report.paper_note.strip()}"]
    if exp.report.setups is not None:
        lines += [""] + setups_layout(rows, exp, heading="###")
    layout = task_kind_layout(rows, exp, heading="###")
    lines += [""] + layout if layout else []
    return lines + [""]


def main(paths: list[str]) -> int:
    lines = ["# Reproduction report", "",
             "Rebuilt from the stored rows by `make report` (and at the end of `make reproduce`). "
             "Times in seconds, solver-reported; avg/min/max/median over successful runs as the "
             "paper; SGM over all runs with failures at the time limit. `paper_*` columns are "
             "the paper's figures, copied into each experiment YAML under `report.paper`.", ""]
    for p in paths:
        lines += section(p)
    path = RESULTS / "REPORT.md"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines))
    print(f"written: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
