"""Each Table 1 column executed three ways in MuJoCo: open loop with today's plans, open loop
with the variant's plans (a physically valid model), and closed loop with the variant's
(pipeline.tasks.arm_closed_loop). Per column the goals reached within the replay's tolerance
over all goals and over the plans that pass every check (each way's own plans), and the mean
final error.

A variant condition is paired with today's condition whose formulation and solver are its own
with the variant's model options at their defaults (`VARIANT_OPTIONS`), and with the
closed-loop experiment's condition of its own name. The closed-loop experiment's further
columns of that variant (named after it: `ipopt_stc_gap_rate_on_face` of
`ipopt_stc_gap_rate`) each get a row of their own, paired with the same today's condition,
whose open loop with the variant is that column's own replay (its plans, open loop). A
variant column with no closed-loop rows of its own name (or no closed-loop experiment) gets
a row with its closed loop not run.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

VARIANT_OPTIONS = ("gap_rate", "position_update")


def today_of(variant_condition, today_conditions):
    """Today's condition the variant's is made from (None if there is none)."""
    defaults = {k: type(variant_condition.formulation).model_fields[k].default
                for k in VARIANT_OPTIONS}
    base = variant_condition.formulation.model_copy(update=defaults)
    return next((c for c in today_conditions if c.formulation == base
                 and c.solver == variant_condition.solver), None)


def reached(rows: pd.DataFrame, prefix: str) -> tuple[int, int, int, int, float]:
    """(goals reached, goals, of the passing plans reached, passing plans, mean error)."""
    hit = rows[f"{prefix}_success"].eq(True).to_numpy()
    ok = rows.success.astype(bool).to_numpy()
    return (int(hit.sum()), len(rows), int((hit & ok).sum()), int(ok.sum()),
            float(np.nanmean(rows[f"{prefix}_final_error"].to_numpy(float))))


def ways(today, today_rows: pd.DataFrame, variant, variant_rows: pd.DataFrame, closed=None,
         closed_rows: pd.DataFrame | None = None) -> list[dict]:
    """Per variant condition with a counterpart in today's, and per further closed-loop column
    of it (see the module's docstring): its name, today's condition and the three ways'
    figures (`reached`; the closed loop's None where it was not run), each over the trials
    the experiments it draws on all ran."""
    out = []
    ran = set() if closed_rows is None else set(closed_rows.condition)
    for c in variant.conditions:
        base = today_of(c, today.conditions)
        if base is None:
            continue
        todays = today_rows[today_rows.condition == base.name]
        own = variant_rows[variant_rows.condition == c.name]
        columns = [k.name for k in (closed.conditions if closed else []) if k.name in ran
                   and (k.name == c.name or k.name.startswith(c.name + "_"))]
        if c.name not in columns:
            columns.insert(0, None)
        for name in columns:
            loop = None if name is None else closed_rows[closed_rows.condition == name]
            parts = [todays, own if name in (None, c.name) else loop]
            parts += [] if loop is None else [loop]
            trials = set.intersection(*(set(p.trial) for p in parts))
            if not trials:
                continue
            t, v, *cl = (p[p.trial.isin(trials)] for p in parts)
            out.append({"condition": name or c.name, "today": base.name,
                        "open_today": reached(t, "replay"),
                        "open_variant": reached(v, "replay"),
                        "closed_loop": reached(cl[0], "closed_loop") if cl else None})
    return out


WAYS = (("open_today", "open loop, today's plans"), ("open_variant", "open loop, variant"),
        ("closed_loop", "closed loop, variant"))


def ways_markdown(tables: list[tuple[str, list[dict]]]) -> list[str]:
    """The three-way table, one block of rows per half (title, `ways` output)."""
    lines = ["# Table 1's columns executed in MuJoCo three ways", "",
             "Goals reached within the replay's tolerance of all goals, then of the plans "
             "that pass every check (each way's own plans); the mean final error (m or rad).",
             "", "| half | column (today's) | " + " | ".join(
                 f"{label}: reached | of passing | error" for _, label in WAYS) + " |",
             "|---|---|" + "---|---|---|" * len(WAYS)]
    for title, rows in tables:
        for r in rows:
            cells = [title, f"{r['condition']} ({r['today']})"]
            for key, _ in WAYS:
                if r[key] is None:
                    cells += ["not run", "–", "–"]
                    continue
                hit, n, hit_ok, ok, err = r[key]
                cells += [f"{hit} of {n}", f"{hit_ok} of {ok}", f"{err:.3g}"]
            lines.append("| " + " | ".join(cells) + " |")
    return lines + [""]
