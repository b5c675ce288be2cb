"""results/REPORT.md: every implemented table with the paper's figures beside ours.

Usage: python -m pipeline.summary EXPERIMENT.yaml [...]
"""
from __future__ import annotations

import sys

import numpy as np

from pipeline.cli import RESULTS
from pipeline.config import load_experiment
from pipeline.report import (condition_table, declared_table, paper_layout, results_only,
                             write_report)
from pipeline.store import ResultsMissing, UnreadableResults, load_table


def _cell(v) -> str:
    if isinstance(v, (float, np.floating)):
        return "" if np.isnan(v) else f"{v:.4g}"
    return str(v)


def section(yaml_path: str) -> list[str]:
    """One experiment's part of REPORT.md: its paper layout where it declares one, then its
    declared metrics per condition, with links to its full table and figures."""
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
    table = declared_table(condition_table(rows, exp), exp)
    rows, _ = results_only(rows)
    figures = [f for f in exp.report.figures if (RESULTS / f).exists()]
    lines += [f"Full table with statistics and provenance: [{md.relative_to(RESULTS)}]"
              f"({md.relative_to(RESULTS)}) (also `.csv`, `.tex`)." +
              "".join(f" Figure: [{f}]({f})." for f in figures), ""]
    if exp.report.paper_note:
        lines += [f"Paper: {exp.report.paper_note.strip()}", ""]
    layout = paper_layout(rows, exp, heading="###")
    lines += layout + [""] if layout else []
    lines += ["| " + " | ".join(table.columns) + " |", "|" + "---|" * len(table.columns)]
    lines += ["| " + " | ".join(_cell(v) for v in r) + " |" for r in table.itertuples(index=False)]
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
