"""The paper's table run several ways (`report.setups`): one column per paper column, the
paper's figures beside each setup's, and a verdict on each of the paper's claims per setup.

Success is counted two ways: as the paper did (the solver reports converged,
`solver_success`) and with the task's plan checks (`success`). Times are the solver's over the
runs it reports converged, as the paper's. A claim's paired tests run on the trials both
columns share: exact McNemar on the success flags, Wilcoxon signed-rank on the times with the
runs that failed counted at the time limit.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from pipeline.config import Claim, Experiment
from pipeline.stats import mcnemar_exact, wilcoxon_signed_rank

TIME = "solver_time_s"
FLAGS = (("solver_success", "the solver's word"), ("success", "the plan checks"))


def _cell(v: float, rate: bool = False) -> str:
    return "" if v is None or np.isnan(v) else (f"{100 * v:.0f}%" if rate else f"{v:.3g}")


def column_figures(d: pd.DataFrame) -> dict[str, float]:
    """One condition's figures: times over converged runs (s), rates, iterations and the time
    an iteration takes (ms, median over converged runs)."""
    conv = d.solver_success.astype(bool).to_numpy()
    t = d[TIME].to_numpy(float)[conv]
    its = d.iterations.to_numpy(float)[conv]
    per_it = t[its > 0] / its[its > 0]
    return {"time_avg_s": t.mean() if t.size else np.nan,
            "time_min_s": t.min() if t.size else np.nan,
            "time_max_s": t.max() if t.size else np.nan,
            "converged_rate": conv.mean() if len(d) else np.nan,
            "success_rate": d.success.astype(bool).mean() if len(d) else np.nan,
            "iterations_median": np.median(its) if its.size else np.nan,
            "ms_per_iteration": 1e3 * np.median(per_it) if per_it.size else np.nan,
            "trials": float(len(d))}


ROWS = (("time_avg_s", "time avg (s)", False), ("time_min_s", "time min (s)", False),
        ("time_max_s", "time max (s)", False), ("converged_rate", "converged", True),
        ("success_rate", "success with the plan checks", True),
        ("iterations_median", "iterations (median)", False),
        ("ms_per_iteration", "ms an iteration (median)", False), ("trials", "trials", False))


def _paper_figures(exp: Experiment, column: int) -> dict[str, float]:
    """The paper's figures of a column; its success rate is the solver's word."""
    paper = exp.report.paper.get(exp.report.setups.paper_figures[column], {})
    out = {k: paper[k] for k in ("time_avg_s", "time_min_s", "time_max_s") if k in paper}
    if "success_rate" in paper:
        out["converged_rate"] = paper["success_rate"]
    return out


def _paired(df: pd.DataFrame, a: str, b: str, flag: str, limit: float):
    """(rate a, rate b, McNemar p, Wilcoxon p, trials) on the trials a and b share."""
    da, db = (df[df.condition == c].set_index("trial") for c in (a, b))
    common = da.index.intersection(db.index)
    if len(common) == 0:
        return (np.nan,) * 4 + (0,)
    sa, sb = (x.loc[common, flag].astype(bool).to_numpy() for x in (da, db))
    ta = np.where(sa, da.loc[common, TIME].fillna(limit), limit)
    tb = np.where(sb, db.loc[common, TIME].fillna(limit), limit)
    return (sa.mean(), sb.mean(), mcnemar_exact(int((sa & ~sb).sum()), int((~sa & sb).sum())),
            wilcoxon_signed_rank(ta, tb), len(common))


def judge(claim: Claim, fa: dict, fb: dict, rate_a: float, rate_b: float) -> tuple[bool, str]:
    """Whether `claim` holds on figures fa (better) and fb (than), and why not."""
    misses = []
    ta, tb = fa.get("time_avg_s", np.nan), fb.get("time_avg_s", np.nan)
    cut = 1.0 - ta / tb if tb and not np.isnan(tb) else np.nan
    if claim.time_cut_above is not None and not cut > claim.time_cut_above:
        misses.append(f"time cut {_cell(cut)} <= {claim.time_cut_above:g}")
    if claim.faster and not ta < tb:
        misses.append(f"not faster ({_cell(ta)} s against {_cell(tb)} s)")
    ratio = rate_a / rate_b if rate_b else np.inf
    if claim.success_ratio_above is not None and not ratio > claim.success_ratio_above:
        misses.append(f"success ratio {_cell(ratio)} <= {claim.success_ratio_above:g}")
    if claim.more_successful and not rate_a > rate_b:
        misses.append(f"not more successful ({_cell(rate_a, True)} against "
                      f"{_cell(rate_b, True)})")
    return not misses, "; ".join(misses)


def significance(claim: Claim, p_success: float, p_time: float) -> str:
    """', by the figures only (...)' when a paired test behind a criterion that holds has
    p >= 0.05, else ''."""
    weak = []
    if (claim.more_successful or claim.success_ratio_above is not None) and \
            not p_success < 0.05:
        weak.append(f"success p = {_cell(p_success)}")
    if (claim.faster or claim.time_cut_above is not None) and not p_time < 0.05:
        weak.append(f"time p = {_cell(p_time)}")
    return f", by the figures only ({', '.join(weak)})" if weak else ""


def setups_layout(df: pd.DataFrame, exp: Experiment, heading: str = "##") -> list[str]:
    """The paper's table with each setup's figures under the paper's, then the claims."""
    s = exp.report.setups
    ran = {name: row for name, row in s.rows.items()
           if any((df.condition == c).any() for c in row)}
    figures = {name: [column_figures(df[df.condition == c]) for c in row]
               for name, row in ran.items()}
    lines = [f"{heading} The paper's table, {len(s.rows) + 1} ways", "",
             "Per column the paper's figure, then each setup's: " +
             "; ".join(f"**{name}** ({', '.join(f'`{c}`' for c in row)})"
                       for name, row in ran.items()) +
             ". Times are the solver's over the runs it reports converged, as the paper's; the "
             "paper's success rate is its converged rate.", "",
             "| | | " + " | ".join(s.columns) + " |", "|---|---|" + "---|" * len(s.columns)]
    for key, label, rate in ROWS:
        paper = [_paper_figures(exp, i).get(key, np.nan) for i in range(len(s.columns))]
        if not all(np.isnan(paper)):
            lines.append(f"| {label} | the paper | " +
                         " | ".join(_cell(v, rate) for v in paper) + " |")
        for name in ran:
            lines.append(f"| {label} | {name} | " +
                         " | ".join(_cell(f[key], rate) for f in figures[name]) + " |")
    missing = [name for name in s.rows if name not in ran]
    if missing:
        lines += ["", "Not run yet: " + "; ".join(missing) + "."]
    lines += ["", *claims_table(df, exp, figures), ""]
    return lines


def claims_table(df: pd.DataFrame, exp: Experiment, figures: dict) -> list[str]:
    """Each claim under the paper's figures and each setup, success counted both ways."""
    s = exp.report.setups
    if not s.claims:
        return []
    out = ["Each claim of the paper, judged on the paper's figures and on each setup's: "
           "*holds* when every criterion holds on the figures, *by the figures only* when a "
           "paired test behind it is not significant (p >= 0.05); the tests run on the shared "
           "trials (McNemar for success, Wilcoxon for time with failures at the time limit).",
           "",
           "| claim | setup | success counted by | better | than | time (s) | p success | "
           "p time | verdict |", "|---|---|---|---|---|---|---|---|---|"]
    for claim in s.claims:
        ia, ib = s.columns.index(claim.better), s.columns.index(claim.than)
        pa, pb = _paper_figures(exp, ia), _paper_figures(exp, ib)
        if pa and pb:
            ok, why = judge(claim, pa, pb, pa.get("converged_rate", np.nan),
                            pb.get("converged_rate", np.nan))
            out.append(f"| {claim.claim} | the paper | its converged runs | "
                       f"{_cell(pa.get('converged_rate', np.nan), True)} | "
                       f"{_cell(pb.get('converged_rate', np.nan), True)} | "
                       f"{_cell(pa.get('time_avg_s', np.nan))} vs "
                       f"{_cell(pb.get('time_avg_s', np.nan))} | | | "
                       f"{'holds' if ok else 'does not hold: ' + why} |")
        for name, row in s.rows.items():
            if name not in figures:
                continue
            fa, fb = figures[name][ia], figures[name][ib]
            if not (fa["trials"] and fb["trials"]):
                out.append(f"| {claim.claim} | {name} | | | | | | | not run |")
                continue
            for flag, by in FLAGS:
                ra, rb, p_s, p_t, n = _paired(df, row[ia], row[ib], flag, exp.time_limit_s)
                ok, why = judge(claim, fa, fb, ra, rb)
                verdict = f"holds{significance(claim, p_s, p_t)}" if ok else \
                    f"does not hold: {why}"
                out.append(f"| {claim.claim} | {name} | {by} | {_cell(ra, True)} | "
                           f"{_cell(rb, True)} | {_cell(fa['time_avg_s'])} vs "
                           f"{_cell(fb['time_avg_s'])} | {_cell(p_s)} | {_cell(p_t)} | "
                           f"{verdict} ({n} trials) |")
    return out
