"""The arm pushing kind's report layout `closed_loop`: the plans executed open loop and with
re-plans (pipeline.tasks.arm_closed_loop). Per condition: the goals reached and the mean final
error open loop and closed loop, over all plans and over the plans that pass every check, and
how many of the goals closed loop misses it ends beyond; the
re-plans per trial, those not solved and those rejected by the plan checks (with the checks
they failed, commonest first), and their solve time against the budget a real arm would give
them (the time between re-plans)."""
from __future__ import annotations

import numpy as np
import pandas as pd

from pipeline.tasks.arm_execution_ways import reached


def rejected_for(texts: pd.Series) -> dict[str, int]:
    """How many rejected re-plans failed each check, summed over the rows'
    `closed_loop_rejections` ('final_error 9, slack 2')."""
    counts: dict[str, int] = {}
    for text in texts.dropna():
        for item in filter(None, str(text).split(", ")):
            name, n = item.rsplit(" ", 1)
            counts[name] = counts.get(name, 0) + int(n)
    return counts


def closed_loop_layout(df: pd.DataFrame, exp, heading: str = "##") -> list[str]:
    lines = [f"{heading} Open loop and closed loop in MuJoCo", "",
             "Per condition: the goals the MuJoCo replay reaches within its tolerance open loop "
             "(the plan tracked as planned) and closed loop (re-planned from the measured state "
             "over the knots that remain), over all plans and over those that pass every plan "
             "check; then the re-plans, their solve time (the simulation waits for each) and "
             "the share solved within the time between re-plans.", "",
             "| condition | plans (pass) | open loop: reach | of passing | mean error | "
             "closed loop: reach | of passing | mean error | misses past the goal | "
             "re-plans a trial | not solved | "
             "rejected | rejected for | solve median / max | within budget (s) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for c in exp.conditions:
        d = df[df.condition == c.name]
        if d.empty or "closed_loop_success" not in d:
            continue
        cl = c.task.replay.closed_loop
        cells = [f"{c.name}", f"{len(d)} ({int(d.success.astype(bool).sum())})"]
        for prefix in ("replay", "closed_loop"):
            hit, _, hit_ok, _, err = reached(d, prefix)
            cells += [f"{hit}", f"{hit_ok}", f"{err:.3g}"]
        cells.append(_past_goal(d))
        replans = d["closed_loop_replans"].to_numpy(float)
        budget = cl.every_knots * c.task.horizon.h
        cells.append(f"{np.nanmean(replans):.1f}")
        for kind in ("failed", "rejected"):
            count = d.get(f"closed_loop_replans_{kind}", pd.Series(np.nan, index=d.index))
            count = count.to_numpy(float)
            cells.append("–" if np.isnan(count).all()    # rows from before the column
                         else f"{np.nansum(count) / max(np.nansum(replans), 1):.0%}")
        cells.append(_reasons(d))
        cells += [f"{np.nanmedian(d['closed_loop_replan_time_median_s']):.2f} / "
                  f"{np.nanmax(d['closed_loop_replan_time_max_s']):.2f}",
                  f"{np.nanmean(d['closed_loop_replans_in_budget']):.0%} ({budget:g})"]
        lines.append("| " + " | ".join(cells) + " |")
    return lines + [""]


def _before_column(d: pd.DataFrame, column: str) -> bool:
    """The condition's rows are from before `column` existed (other rows may have it)."""
    return column not in d or d[column].isna().all()


def _past_goal(d: pd.DataFrame) -> str:
    """Of the goals closed loop misses, how many it ends beyond (a dash for rows from before
    the column)."""
    if _before_column(d, "closed_loop_past_goal"):
        return "–"
    missed = ~d["closed_loop_success"].astype(bool)
    return f"{int(d.loc[missed, 'closed_loop_past_goal'].astype(bool).sum())} of {int(missed.sum())}"


def _reasons(d: pd.DataFrame, shown: int = 3) -> str:
    """The commonest checks the rejected re-plans failed, each as a share of those re-plans
    ('final_error 60%, slack 30%'); a dash for rows from before the column."""
    if _before_column(d, "closed_loop_rejections"):
        return "–"
    counts = rejected_for(d["closed_loop_rejections"])
    rejected = max(np.nansum(d["closed_loop_replans_rejected"].to_numpy(float)), 1)
    top = sorted(counts.items(), key=lambda c: (-c[1], c[0]))[:shown]
    return ", ".join(f"{name} {n / rejected:.0%}" for name, n in top) or "none"
