"""The arm pushing kind's report layout `table1`: the paper's Table 1, one column per
condition; times (s) over the runs the solver reports converged (the paper's statistic) with
the paper's figure beside ours, the converged and success rates, and the same times over
successful runs."""
from __future__ import annotations

import numpy as np
import pandas as pd

TIME = "solver_time_s"


def table1_layout(df: pd.DataFrame, exp, heading: str = "##") -> list[str]:
    """The paper's Table 1 layout: one column per condition; time avg / min / max (s) over the
    runs the solver reports converged (the paper's statistic) with the paper's figure beside
    ours, the converged and success rates, and the same times over successful runs."""
    names = [c.name for c in exp.conditions if (df.condition == c.name).any()]
    rows: dict[str, list[str]] = {}

    def cell(v: float, rate: bool = False) -> str:
        return "" if v is None or np.isnan(v) else (f"{100 * v:.0f}%" if rate else f"{v:.2f}")

    for name in names:
        d = df[df.condition == name]
        conv = d.solver_success.astype(bool).to_numpy()
        ok = d.success.astype(bool).to_numpy()
        paper = exp.report.paper.get(name, {})
        for label, values, mask in (("converged", d[TIME].to_numpy(float), conv),
                                    ("successful", d[TIME].to_numpy(float), ok)):
            t = values[mask]
            for key, stat in (("avg", np.mean), ("min", np.min), ("max", np.max)):
                mine = cell(stat(t) if t.size else np.nan)
                theirs = cell(paper.get(f"time_{key}_s", np.nan)) if label == "converged" else ""
                rows.setdefault(f"time {key} over {label} runs (s)", []).append(
                    f"{mine} ({theirs})" if theirs else mine)
        rows.setdefault("converged rate", []).append(cell(conv.mean(), rate=True))
        success = paper.get("success_rate", np.nan)
        rows.setdefault("success rate", []).append(
            cell(ok.mean(), rate=True) + (f" ({cell(success, rate=True)})"
                                          if not np.isnan(success) else ""))
        rows.setdefault("trials", []).append(str(len(d)))
    header = ["| | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]
    body = [f"| {k} | " + " | ".join(v) + " |" for k, v in rows.items()]
    return [f"{heading} As the paper's Table 1", "",
            "Times are the solver's over the runs it reports converged, as the paper's; the "
            "paper's figure in brackets (its CPU: AMD Ryzen 7 2700X). Success adds the task's "
            "checks to the solver's word.", "", *header, *body, ""]
