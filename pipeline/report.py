"""Tables from stored rows alone: Markdown, CSV and LaTeX.

table.md opens with the paper's layout (the experiment's setups and its task kind's layout)
where the experiment declares one, then the declared metrics per condition, the paired tests
and the failure reasons, and ends with how the rows were made. The full condition table is
table.csv and table.tex.

Per condition, as the paper's Table 1: average / min / max time over successful runs and the
success rate; plus the median over successful runs, the shifted geometric mean over all runs
with failures counted at the time limit (shift stated in the header), a 95% Wilson interval
for the success rate, paired tests against the baseline condition on the same trials (exact
McNemar for success, Wilcoxon signed-rank for time, failures at the time limit), and the
number of trials. Times are the solver-reported solve times (`solver_time_s`).
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pandas as pd

from pipeline.config import Experiment
from pipeline.runner import SKIPPED_FILE
from pipeline.setups import setups_layout
from pipeline.stats import (mcnemar_exact, shifted_geometric_mean, wilcoxon_signed_rank,
                            wilson_interval)
from pipeline.store import UnreadableResults, load_table
from pipeline.statuses import MIN_CPU_SHARE, RETRIED, starved_rows

TIME = "solver_time_s"


def paired(df: pd.DataFrame, a: str, b: str, limit: float) -> tuple[float, float, int]:
    """McNemar and Wilcoxon p-values of conditions a vs b on their common trials."""
    da = df[df.condition == a].set_index("trial")
    db = df[df.condition == b].set_index("trial")
    common = da.index.intersection(db.index)
    if len(common) == 0:
        return float("nan"), float("nan"), 0
    sa, sb = da.loc[common, "success"].astype(bool), db.loc[common, "success"].astype(bool)
    ta = np.where(sa, da.loc[common, TIME].fillna(limit), limit)
    tb = np.where(sb, db.loc[common, TIME].fillna(limit), limit)
    return (mcnemar_exact(int((sa & ~sb).sum()), int((~sa & sb).sum())),
            wilcoxon_signed_rank(ta, tb), len(common))


def _median_reported(iterations: pd.Series) -> float:
    """The median over the trials that report a count: a trial killed at its time limit or
    crashed has none (recorded as -1, pipeline.trial.failed_row); NaN if no trial has one."""
    counts = iterations.to_numpy(dtype=float)
    counts = counts[counts >= 0]
    return float(np.median(counts)) if counts.size else float("nan")


def results_only(df: pd.DataFrame) -> tuple[pd.DataFrame, dict[str, int]]:
    """The rows that are results, and per condition how many are not (the machine's doing or
    a Ctrl-C, pipeline.trial.RETRIED): left out of every statistic, retried by the next run."""
    retried = df.status.isin(RETRIED)
    return df[~retried], df[retried].groupby("condition").size().to_dict()


def condition_table(df: pd.DataFrame, exp: Experiment) -> pd.DataFrame:
    """One row of statistics per condition, in the YAML's order (rows that are no result
    counted apart, in `retried`)."""
    df, machine = results_only(df)
    shift = exp.report.time_shift_s
    limit = exp.time_limit_s
    base = exp.report.baseline
    out = []
    for c in exp.conditions:
        d = df[df.condition == c.name]
        if d.empty:
            if machine.get(c.name):
                out.append({"condition": c.name, "trials": 0, "retried": machine[c.name]})
            continue
        ok = d.success.astype(bool).to_numpy()
        t_ok = d.loc[ok, TIME].to_numpy(dtype=float)
        t_all = np.where(ok, d[TIME].fillna(limit).to_numpy(dtype=float), limit)
        lo, hi = wilson_interval(int(ok.sum()), len(d))
        row = {"condition": c.name, "formulation": d.formulation.iloc[0], "solver": d.solver.iloc[0],
               "trials": len(d), "success_rate": ok.mean(), "success_ci_low": lo,
               "success_ci_high": hi,
               "time_avg_s": t_ok.mean() if t_ok.size else np.nan,
               "time_min_s": t_ok.min() if t_ok.size else np.nan,
               "time_max_s": t_ok.max() if t_ok.size else np.nan,
               "time_median_s": np.median(t_ok) if t_ok.size else np.nan,
               "time_sgm_all_s": shifted_geometric_mean(t_all, shift),
               "iterations_median": _median_reported(d.iterations),
               "timeouts": int((d.status == "timeout").sum()),
               "crashes": int(d.status.isin(["crashed", "error"]).sum()),
               "retried": machine.get(c.name, 0)}
        for m in exp.report.metrics:
            values = d[m].astype(float) if m in d else pd.Series(dtype=float)
            row[f"{m}_mean"] = values.mean()
            row[f"{m}_min"] = values.min()
            row[f"{m}_max"] = values.max()
        if base and base != c.name and (df.condition == base).any():
            row["mcnemar_p_vs_baseline"], row["wilcoxon_p_vs_baseline"], _ = \
                paired(df, c.name, base, limit)
        paper = exp.report.paper.get(c.name, {})
        for k, v in paper.items():
            row[f"paper_{k}"] = v
        out.append(row)
    return pd.DataFrame(out)


DECLARED = ("condition", "trials", "success_rate", "time_avg_s", "time_median_s",
            "iterations_median")


def declared_table(table: pd.DataFrame, exp: Experiment) -> pd.DataFrame:
    """The condition table narrowed to what the experiment declares: success, time and
    iterations, each of `report.metrics` as its mean, and the paper's figures."""
    cols = [*DECLARED, *(f"{m}_mean" for m in exp.report.metrics),
            *(c for c in table.columns if c.startswith("paper_"))]
    return table.reindex(columns=cols)


def task_kind_layout(df: pd.DataFrame, exp: Experiment, heading: str = "##") -> list[str]:
    """The report layout `report.layout` names, from its conditions' task kind (none for
    'rows')."""
    if exp.report.layout == "rows":
        return []
    layouts = {name: draw for c in exp.conditions for name, draw in c.task_kind.layouts}
    return layouts[exp.report.layout](df, exp, heading)


def paper_layout(df: pd.DataFrame, exp: Experiment, heading: str = "##") -> list[str]:
    """The experiment's own layouts from result rows: its setups (the paper's table several
    ways) and its task kind's `report.layout`; none for an experiment that declares neither."""
    lines = setups_layout(df, exp, heading=heading) if exp.report.setups is not None else []
    return lines + task_kind_layout(df, exp, heading)


def paired_tests(df: pd.DataFrame, exp: Experiment) -> list[str]:
    """Paired tests of the `report.pairs` on their common trials."""
    if not exp.report.pairs:
        return []
    lines = ["## Paired comparisons (the same goals)", "",
             "| A | B | trials | success A | success B | exact McNemar p | Wilcoxon p (time, "
             "failures at the limit) |", "|---|---|---|---|---|---|---|"]
    for a, b in exp.report.pairs:
        if not ((df.condition == a).any() and (df.condition == b).any()):
            continue
        p_succ, p_time, n = paired(df, a, b, exp.time_limit_s)
        rate = {c: df[df.condition == c].success.astype(bool).mean() for c in (a, b)}
        lines.append(f"| {a} | {b} | {n} | {rate[a]:.2f} | {rate[b]:.2f} | {p_succ:.3g} | "
                     f"{p_time:.3g} |")
    return lines + [""]


def provenance(df: pd.DataFrame, exp: Experiment, skipped: dict) -> list[str]:
    """How the rows were made and what the statistics are, as bullets."""
    first = df.iloc[0]
    versions = ", ".join(f"{c.removeprefix('version_')} {first[c]}" for c in df.columns
                         if c.startswith("version_") and first[c] != "absent")
    lines = [f"- rows: {len(df)}; seed {exp.seed}; time limit {exp.time_limit_s} s per trial",
             f"- code: git {', '.join(sorted(df.git_commit.unique()))}",
             f"- CPU: {', '.join(sorted(df.cpu_model.unique()))}; executor: "
             f"{', '.join(sorted(df.executor.unique()))}",
             f"- dates: {df.date.min()} .. {df.date.max()}",
             f"- versions: {versions}",
             f"- times: solver-reported solve time per trial (a closed-loop episode: the sum over "
             f"its solves); avg/min/max/median over successful runs; "
             f"SGM = shifted geometric mean over all runs with failures at the time limit, "
             f"shift {exp.report.time_shift_s} s",
             f"- task metrics ({', '.join(exp.report.metrics) or 'none'}): mean, min and max over "
             f"all trials of the condition",
             "- success: 95% Wilson interval" + (
                 f"; paired tests vs baseline `{exp.report.baseline}`: exact McNemar "
                 "(success), Wilcoxon signed-rank (time)" if exp.report.baseline else "")]
    retried = int(df.status.isin(RETRIED).sum())
    if retried:
        lines.append(f"- {retried} rows are no result (a trial killed from outside it, starved "
                     "of CPU, or stopped by Ctrl-C) and are left out of every statistic; the "
                     "next run retries them (`retried`)")
    starved = starved_rows(df)
    if not starved.empty:
        lines.append(f"- {len(starved)} rows ran starved of CPU (on a CPU "
                     f"for less than {MIN_CPU_SHARE:.0%} of their wall time, `cpu_share`): "
                     f"their outcomes stand, their times are the machine's; no reference "
                     f"takes them")
    if skipped:
        lines.append("- skipped (unavailable here): " +
                     "; ".join(f"`{k}` ({v})" for k, v in skipped.items()))
    return lines


def _markdown(table: pd.DataFrame) -> str:
    cols = list(table.columns)
    fmt = []
    for _, r in table.iterrows():
        cells = []
        for c in cols:
            v = r[c]
            if isinstance(v, float):
                cells.append("" if np.isnan(v) else (f"{v:.3g}" if "p_" in c or "rate" in c
                                                     or "ci" in c else f"{v:.4g}"))
            else:
                cells.append(str(v))
        fmt.append("| " + " | ".join(cells) + " |")
    return "\n".join(["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols), *fmt])


def write_report(exp: Experiment, out_dir: Path) -> tuple[Path, str]:
    """Write table.md / table.csv / table.tex under out_dir; return the Markdown path and text."""
    out_dir = Path(out_dir)
    df = load_table(out_dir)
    if df.empty:
        raise ValueError(f"{out_dir}: no stored rows to report")
    skipped_path = out_dir / SKIPPED_FILE
    try:
        skipped = json.loads(skipped_path.read_text()) if skipped_path.exists() else {}
    except (OSError, ValueError) as exc:
        raise UnreadableResults(f"{skipped_path} cannot be read ({exc}); python -m pipeline "
                                "run EXPERIMENT.yaml rewrites it") from None
    table = condition_table(df, exp)
    failures = df[~df.success.astype(bool)].groupby("condition").failure_reason.agg(
        lambda s: s.str.split(";").str[0].value_counts().head(3).to_dict())
    made = provenance(df, exp, skipped)
    df, _ = results_only(df)
    lines = [f"# {exp.name}", "", exp.description.strip(), ""]
    if exp.report.paper_note:
        lines += [f"The paper: {exp.report.paper_note.strip()}", ""]
    lines += paper_layout(df, exp)
    lines += ["## The declared metrics", "", _markdown(declared_table(table, exp)), ""]
    lines += paired_tests(df, exp)
    if len(failures):
        lines += ["## Most common failure reasons", ""]
        lines += [f"- `{c}`: " + "; ".join(f"{k} ({v}x)" for k, v in r.items())
                  for c, r in failures.items()]
        lines.append("")
    lines += ["## How these rows were made", "", *made,
              f"- every statistic of every condition ({len(table.columns)} columns): "
              "`table.csv`, `table.tex`"]
    text = "\n".join(lines) + "\n"
    md = out_dir / "table.md"
    written = {out_dir / "table.csv": lambda p: table.to_csv(p, index=False),
               out_dir / "table.tex": lambda p: table.to_latex(p, index=False,
                                                               float_format="%.4g", na_rep=""),
               md: lambda p: p.write_text(text)}
    for path, write in written.items():     # every table in full before any replaces its
        write(path.with_name(f".{path.name}.tmp"))  # predecessor: none is left half-written
    for path in written:
        os.replace(path.with_name(f".{path.name}.tmp"), path)
    return md, text
