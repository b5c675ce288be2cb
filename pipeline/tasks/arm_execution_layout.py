"""The arm pushing kind's report layout `execution`: the failure decomposition's table (the
replays of pipeline.tasks.arm_execution). Per condition and replay: the mean final error (m or
rad, from the goal), the share of the MuJoCo replay's mean error the replay removes
(1 - its mean / the replay's, over the plans both finish), and how many plans reach the goal,
over all plans and over the plans that pass every check."""
from __future__ import annotations

import numpy as np
import pandas as pd

from pipeline.tasks.arm_execution import MODES

REPLAYS = (("MuJoCo replay (PD law)", "replay"), ("servoj", "replay_servoj"),
           *((mode.replace("_", " "), f"cause_{mode}") for mode in MODES))


def execution_layout(df: pd.DataFrame, exp, heading: str = "##") -> list[str]:
    lines = [f"{heading} Why the plans fail in MuJoCo", "",
             "Per replay: the mean final error from the goal, the share of the MuJoCo replay's "
             "mean error it removes (over the plans both finish), and the plans that reach the "
             "goal within the replay's tolerance, over all plans and over those that pass every "
             "plan check. A replay that leaves a plan unfinished (a fine step's sub-step not "
             "solved) counts as failed; `released` starts at the knot after the plan's last "
             "force (the release knot's median is given).", ""]
    for c in exp.conditions:
        d = df[df.condition == c.name]
        if d.empty:
            continue
        ok = d.success.astype(bool).to_numpy()
        base = d["replay_final_error"].to_numpy(float)
        lines += [f"**{c.name}** ({len(d)} plans, {int(ok.sum())} pass every check; release "
                  f"knot median {np.nanmedian(d['cause_release_knot']):g} of "
                  f"{c.task.horizon.n})", "",
                  "| replay | mean final error | share of the replay's error removed | "
                  "reach the goal | of the plans that pass |", "|---|---|---|---|---|"]
        for label, prefix in REPLAYS:
            if f"{prefix}_final_error" not in d:
                continue
            err = d[f"{prefix}_final_error"].to_numpy(float)
            hit = d[f"{prefix}_success"].eq(True).to_numpy()
            both = np.isfinite(err) & np.isfinite(base)
            share = (1 - err[both].mean() / base[both].mean()) if both.any() else np.nan
            mean = f"{np.nanmean(err):.3g}" if np.isfinite(err).any() else "none finished"
            lines.append(f"| {label} | {mean} | "
                         f"{'' if np.isnan(share) or prefix == 'replay' else f'{share:.0%}'} | "
                         f"{int(hit.sum())} of {len(d)} | {int((hit & ok).sum())} of "
                         f"{int(ok.sum())} |")
        lines.append("")
    return lines
