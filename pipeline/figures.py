"""Figures rebuilt from stored rows and trajectories (PNG and PDF under results/).

    python -m pipeline.figures fig3 experiments/fig3_line.yaml experiments/fig3_eight.yaml
    python -m pipeline.figures fig4 experiments/fig3_eight.yaml
    python -m pipeline.figures candidates experiments/contact_candidates.yaml
    python -m pipeline.figures paths fig5 experiments/hw_line.yaml experiments/hw_circle.yaml
    python -m pipeline.figures camera experiments/hw_camera_study.yaml
    python -m pipeline.figures execution experiments/table1_execution_activation.yaml ...
    python -m pipeline.figures ways TODAY.yaml VARIANT.yaml CLOSED.yaml [TODAY.yaml ...]

Fig. 3: per controller, the distribution of compute time per control step and of tracking
error (line: mean error per episode; eight: error at every control step). Fig. 4(a): the
eight's reference and executed paths per controller. Candidates: success rate, solve time and
active pairs against the number of contact candidates, per solver and contact activation
(from the fresh rows or, where there are none, the shipped reference).
Paths (Fig. 4(b), 5, 6): each shape of the hardware trials once, the reference and the block's
path (the rig's truth) under the paper's controller and the project's best
(`report.compare`), external pushes as arrows, and every trial's panel (with the pusher's path)
as a file of its own. Camera: the
tracking and estimation errors against the tracker's latency, one line per position noise, one
column per controller (the grid's name before `_latency`). Execution: for the first goals of
each condition of the Table 1 execution experiments, the box's planned path, its MuJoCo
replay's and each cause replay's (the translation task in the plane, the rotation task's
angle against time). Ways: per Table 1 column, the goals its plans reach in MuJoCo open loop
(today's plans, the variant's) and closed loop (pipeline.tasks.arm_execution_ways), from each
experiment's fresh rows or, where it has none, its shipped reference; also as
results/table1_ways.md.
"""
from __future__ import annotations


import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from pipeline.cli import REFERENCE, RESULTS  # noqa: E402
from pipeline.config import load_experiment  # noqa: E402
from pipeline.store import ResultsMissing, load_table  # noqa: E402
from pipeline.tasks.arm_execution_ways import WAYS, ways_markdown  # noqa: E402
from pipeline.tasks.arm_execution_ways import ways as execution_ways  # noqa: E402
from pipeline.tasks.pushing.tracking import control_step_times, tracking_errors  # noqa: E402


def stored(exp) -> tuple[Path, pd.DataFrame]:
    """An experiment's folder and rows: its fresh run's, or its shipped reference's where it has
    no fresh run (with the trajectory fields its figures draw, pipeline.figure_trajectories)."""
    try:
        return RESULTS / exp.name, load_table(RESULTS / exp.name)
    except ResultsMissing:
        return REFERENCE / exp.name, load_table(REFERENCE / exp.name)


def stored_rows(exp) -> pd.DataFrame:
    return stored(exp)[1]


def episodes(yaml_path: str) -> tuple[str, dict[str, list[dict]]]:
    """Experiment name and, per condition in YAML order, the stored trajectories."""
    exp = load_experiment(yaml_path)
    out, table = stored(exp)
    per = {}
    for c in exp.conditions:
        rows = table[(table.condition == c.name) & table.trajectory_file.notna()]
        missing = [f for f in rows.trajectory_file if not (out / f).exists()]
        if missing:
            raise FileNotFoundError(f"{out / missing[0]} (and {len(missing) - 1} more) missing: "
                                    f"run the experiment, or regenerate its reference "
                                    f"(make reference EXP={exp.name})")
        per[c.name] = [dict(np.load(out / f)) for f in rows.trajectory_file]
    return exp.name, per


def _tracking_errors(traj: dict) -> np.ndarray:
    return tracking_errors(traj["x_rollout"], traj["x_ref"])


def _save(fig, name: str) -> list[Path]:
    paths = [RESULTS / f"{name}.{ext}" for ext in ("png", "pdf")]
    for p in paths:
        fig.savefig(p, dpi=150, bbox_inches="tight")
    plt.close(fig)
    return paths


def fig3(line_yaml: str, eight_yaml: str) -> list[Path]:
    fig, axes = plt.subplots(2, 2, figsize=(10, 7))
    for row, (yaml_path, per_episode) in enumerate(((line_yaml, True), (eight_yaml, False))):
        name, per = episodes(yaml_path)
        labels = list(per)
        times = [np.concatenate([control_step_times(t) for t in per[c]]) * 1e3 if per[c] else [np.nan]
                 for c in labels]
        errors = [np.array([_tracking_errors(t).mean() for t in per[c]]) if per_episode else
                  np.concatenate([_tracking_errors(t) for t in per[c]]) if per[c] else [np.nan]
                  for c in labels]
        axes[row, 0].boxplot(times, tick_labels=labels, showfliers=True)
        axes[row, 0].set_yscale("log")
        axes[row, 0].set_ylabel("compute time per step (ms)")
        counts = sorted({len(per[c]) for c in labels})
        each = "/".join(str(k) for k in counts)
        axes[row, 0].set_title(f"{name}: time per step ({each} episode"
                               f"{'s' if counts[-1] > 1 else ''} each)")
        axes[row, 1].boxplot([1e3 * e for e in errors], tick_labels=labels)
        axes[row, 1].set_ylabel("tracking error (mm)" + (", mean per episode" if per_episode
                                                         else ", every step"))
        axes[row, 1].set_title(f"{name}: tracking error")
        for ax in axes[row]:  # controller names are long: slant them so they do not overlap
            ax.tick_params(axis="x", labelrotation=30)
            plt.setp(ax.get_xticklabels(), ha="right", rotation_mode="anchor")
    fig.tight_layout()
    return _save(fig, "fig3")


def fig4(eight_yaml: str) -> list[Path]:
    name, per = episodes(eight_yaml)
    cols = min(len(per), 3)
    rows = -(-len(per) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 5.2 * rows), squeeze=False)
    for ax in axes.flat[len(per):]:
        ax.set_visible(False)
    for ax, (cond, trajs) in zip(axes.flat, per.items()):
        if trajs:
            t = trajs[0]
            ax.plot(*t["x_ref"][:2], color="0.2", lw=1.0, label="reference")
            ax.plot(*t["x_rollout"][:2], color="tab:blue", lw=1.0, label="actual")
        ax.set_title(cond)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.legend(loc="upper right", fontsize=8)
    fig.suptitle(f"{name}: reference and actual paths")
    fig.tight_layout()
    return _save(fig, "fig4a")


def candidates(yaml_path: str) -> list[Path]:
    """Success rate, median solve time over converged runs (bars: min to max) and mean active
    pairs per trial against the number of candidate pairs; one line per (solver, activation)."""
    exp = load_experiment(yaml_path)
    table = stored_rows(exp)
    lines: dict[str, list[tuple]] = {}
    for c in exp.conditions:
        d = table[table.condition == c.name]
        if d.empty:
            continue
        conv = d.solver_success.astype(bool)
        t = d.solver_time_s[conv].to_numpy(float)
        act = c.formulation.activation
        key = (f"{c.solver.name} (tol {c.solver.tol:g}), activation {act.task}"
               + (", as written" if act.complementarity == "replaced" and act.task != "none"
                  else "") + f"; {c.trial_count(exp.trials)} goals")
        lines.setdefault(key, []).append((
            len(c.task.scene.pairs), d.success.astype(bool).mean(),
            *((np.median(t), t.min(), t.max()) if t.size else (np.nan,) * 3),
            d.active_pairs.mean()))
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.8))
    for key, pts in lines.items():
        n, rate, med, lo, hi, active = np.array(sorted(pts)).T
        axes[0].plot(n, rate, marker="o", label=key)
        axes[1].errorbar(n, med, yerr=[med - lo, hi - med], marker="o", capsize=3, label=key)
        axes[2].plot(n, active, marker="o", label=key)
    counts = sorted({len(c.task.scene.pairs) for c in exp.conditions})
    for ax, label in zip(axes, ("success rate", "solve time, converged runs (s)",
                                "pairs with a force, mean per trial")):
        ax.set_xscale("log", base=2)
        ax.set_xticks(counts, [str(n) for n in counts])
        ax.set_xlabel("contact candidates")
        ax.set_ylabel(label)
    axes[1].set_yscale("log")
    fig.legend(*axes[0].get_legend_handles_labels(), loc="lower center", ncol=2, fontsize=8)
    fig.suptitle(f"{exp.name}: the same goals on every line (the first of them where a line "
                 f"has fewer); success by the plan checks")
    fig.tight_layout(rect=(0, 0.22, 1, 1))
    return _save(fig, "candidates")


PATH_COLOURS = ("tab:orange", "tab:blue")   # the paper's controller, the project's best


def _trial_path(ax, t: dict, colour: str, label: str, row) -> None:
    """One trial's block path (the rig's truth, mm) on `ax`, an x where a safety stop ended it,
    its pushes as arrows."""
    block = 1e3 * np.asarray(t["block_true"][:2])
    stopped = bool(row.get("stops")) if row is not None else False
    error = row.get("tracking_error_mean_m") if row is not None else None
    text = label + (f", {1e3 * error:.1f} mm mean" if error is not None and np.isfinite(error)
                    else "") + (", stopped" if stopped else "")
    ax.plot(*block, color=colour, lw=1.1, label=text)
    if stopped and block.shape[1]:
        ax.plot(*block[:, -1], "x", color=colour, ms=9, mew=2)
    for push in np.atleast_2d(t["pushes"]):  # [t, x, y, impulse x, impulse y]
        if push.size:
            tip = 1e3 * push[1:3]
            ax.annotate("", xy=tip, xytext=tip - 200 * push[3:5],
                        arrowprops={"color": "tab:red", "width": 1.5, "headwidth": 6})


def _paths_panel(ax, name: str, rows, trajs: dict, pair) -> None:
    """One shape: its reference, and the block's path under each controller of `pair`."""
    first = trajs.get(pair[0]) or trajs.get(pair[1])
    ax.plot(*(1e3 * np.asarray(first["x_ref"][:2])), color="0.45", lw=2.2, alpha=0.5,
            label="reference")
    for cond, colour in zip(pair, PATH_COLOURS):
        if cond in trajs:
            _trial_path(ax, trajs[cond], colour, cond, rows.get(cond))
    ax.set_title(f"{name}: {pair[0]} and {pair[1]}", fontsize=9)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.legend(loc="best", fontsize=7)


def paths(argv: list[str]) -> list[Path]:
    """The hardware trials in the paper's layout: `paths NAME EXPERIMENT.yaml ...` draws one
    panel per `report.compare` pair of each experiment (the paper's controller beside the
    project's best, each shape once) into results/NAME.png/pdf, and every trial of those
    experiments as a panel of its own into results/NAME/<experiment>__<condition>.png."""
    name, yaml_paths = argv[0], argv[1:]
    panels, written = [], []
    (RESULTS / name).mkdir(parents=True, exist_ok=True)
    for y in yaml_paths:
        exp = load_experiment(y)
        rows = {r["condition"]: r for r in stored_rows(exp).to_dict("records")}
        exp_name, per = episodes(y)
        trajs = {c: ts[0] for c, ts in per.items() if ts}
        panels += [(exp_name, rows, trajs, pair) for pair in exp.report.compare]
        for cond, t in trajs.items():
            fig, ax = plt.subplots(figsize=(5.0, 4.6), layout="constrained")
            ax.plot(*(1e3 * np.asarray(t["x_ref"][:2])), color="0.45", lw=2.2, alpha=0.5,
                    label="reference")
            _trial_path(ax, t, PATH_COLOURS[1], cond, rows.get(cond))
            ax.plot(*(1e3 * np.asarray(t["pusher_true"][:2])), color="0.2", lw=0.5,
                    label="pusher")
            ax.set_title(f"{exp_name}: {cond}", fontsize=9)
            ax.set_aspect("equal", adjustable="datalim")
            ax.set(xlabel="x (mm)", ylabel="y (mm)")
            ax.legend(loc="best", fontsize=7)
            path = RESULTS / name / f"{exp_name}__{cond}.png"
            fig.savefig(path, dpi=120)
            plt.close(fig)
            written.append(path)
    if not panels:
        raise ValueError(f"{', '.join(yaml_paths)}: no report.compare pair has a stored trial")
    cols = min(len(panels), 3)
    fig, axes = plt.subplots(-(-len(panels) // cols), cols, figsize=(4.6 * cols,
                             4.4 * -(-len(panels) // cols)), squeeze=False, layout="constrained")
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    for ax, panel in zip(axes.flat, panels):
        _paths_panel(ax, *panel)
    fig.suptitle("the block's path (the rig's truth) under the paper's controller and the "
                 "project's best; x: a safety stop; red: an external push")
    return _save(fig, name) + written


def camera(yaml_path: str) -> list[Path]:
    exp = load_experiment(yaml_path)
    table = stored_rows(exp).set_index("condition")
    points: dict[str, dict[float, list]] = {}  # controller -> noise -> (latency, row)
    for c in exp.conditions:
        if c.name in table.index:
            tracker = c.task.rig.sim.profile.tracker
            points.setdefault(c.name.split("_latency")[0], {}).setdefault(
                tracker.position_noise_m, []).append((tracker.latency_s, table.loc[c.name]))
    fig, axes = plt.subplots(2, len(points), figsize=(4.6 * len(points), 6.4), squeeze=False)
    for col, (controller, per_noise) in enumerate(points.items()):
        for noise, pts in sorted(per_noise.items()):
            pts.sort(key=lambda p: p[0])
            lat = 1e3 * np.array([p[0] for p in pts])
            for row, metric in enumerate(("tracking_error_mean_m", "estimation_error_mean_m")):
                stopped = np.array([bool(p[1].stops) for p in pts])
                y = 1e3 * np.array([p[1][metric] for p in pts], float)
                line = axes[row, col].plot(lat, y, marker="o", label=f"noise {1e3 * noise:g} mm")
                axes[row, col].plot(lat[stopped], y[stopped], "x", ms=10,
                                    color=line[0].get_color())
        axes[0, col].set_title(controller)
        axes[0, col].set_ylabel("tracking error, mean (mm)")
        axes[1, col].set_ylabel("estimation error, mean (mm)")
        axes[1, col].set_xlabel("tracker latency (ms)")
        axes[0, col].legend(fontsize=8)
    fig.suptitle(f"{exp.name}: one lap of the circle per point (x: stopped by a safety limit)")
    fig.tight_layout()
    return _save(fig, "camera")


EXECUTION_GOALS = 3  # goals a condition in the execution figure
CAUSE_COLOURS = {"kinematic_arm": "tab:blue", "plan_forces": "tab:green",
                 "fine_step": "tab:orange", "fine_step_kinematic": "tab:purple",
                 "released": "tab:brown"}


def execution(yaml_paths: list[str]) -> list[Path]:
    panels = [(f"{name}: {cond}, goal {i}", t) for y in yaml_paths
              for name, per in [episodes(y)] for cond, trajs in per.items()
              for i, t in enumerate(trajs[:EXECUTION_GOALS])]
    cols = EXECUTION_GOALS
    rows = max(-(-len(panels) // cols), 1)
    fig, axes = plt.subplots(rows, cols, figsize=(4.4 * cols, 3.8 * rows), squeeze=False)
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    for ax, (title, t) in zip(axes.flat, panels):
        paths = [("plan", t["q_box"], "0.1", 1.6), ("MuJoCo replay", t["replay_q_box"],
                                                    "tab:red", 1.2)]
        paths += [(mode.replace("_", " "), t[f"cause_{mode}_q_box"], color, 0.9)
                  for mode, color in CAUSE_COLOURS.items() if f"cause_{mode}_q_box" in t]
        for label, q_box, color, lw in paths:
            if q_box.shape[0] == 2:
                ax.plot(q_box[0], q_box[1], color=color, lw=lw, label=label)
            else:
                ax.plot(t["time_s"], q_box[0], color=color, lw=lw, label=label)
        goal = np.atleast_1d(t["goal"])
        if goal.size == 2:
            ax.plot(*goal, "k*", ms=9, label="goal")
            ax.set_aspect("equal", adjustable="datalim")
            ax.set_xlabel("x (m)")
            ax.set_ylabel("y (m)")
        else:
            ax.axhline(goal[0], color="k", ls=":", lw=0.8, label="goal")
            ax.set_xlabel("time (s)")
            ax.set_ylabel("box angle (rad)")
        ax.set_title(title, fontsize=8)
        ax.legend(fontsize=6, loc="best")
    fig.suptitle("Table 1 plans: the box as planned, replayed, and replayed without each cause")
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.3 / fig.get_figheight()))
    return _save(fig, "table1_execution")


def ways(yaml_paths: list[str]) -> list[Path]:
    if not yaml_paths or len(yaml_paths) % 3:
        raise SystemExit("ways: give the experiments in threes: today's, the variant's, the "
                         "closed loop's or - where none was run (one three per Table 1 half "
                         "and setup)")
    tables = []
    for i in range(0, len(yaml_paths), 3):
        exps = [None if y == "-" else load_experiment(y) for y in yaml_paths[i:i + 3]]
        tables.append((exps[0].name, execution_ways(*(x for e in exps for x in (
            (None, None) if e is None else (e, stored_rows(e)))))))
    (RESULTS / "table1_ways.md").write_text("\n".join(ways_markdown(tables)))
    rows = [r for _, t in tables for r in t]
    fig, ax = plt.subplots(figsize=(0.7 * max(len(rows), 2) + 2, 4.8))
    x = np.arange(len(rows))
    for j, (key, label) in enumerate(WAYS):
        share = [np.nan if r[key] is None else 100 * r[key][0] / max(r[key][1], 1)
                 for r in rows]
        ax.bar(x + (j - 1) * 0.27, share, 0.27, label=label)
    ax.set_xticks(x, [r["condition"] for r in rows], rotation=30, ha="right", fontsize=8)
    ax.set_ylabel("goals reached in MuJoCo (%)")
    ax.set_ylim(0, 100)
    ax.legend(fontsize=8)
    ax.set_title("Table 1's columns executed open loop (today's plans, the variant's) and "
                 "closed loop", fontsize=9)
    fig.tight_layout()
    return [RESULTS / "table1_ways.md", *_save(fig, "table1_ways")]


FIGURES = {"fig3": lambda a: fig3(*a[:2]), "fig4": lambda a: fig4(a[0]),
           "candidates": lambda a: candidates(a[0]),
           "camera": lambda a: camera(a[0]), "execution": execution, "paths": paths,
           "ways": ways}


def main(argv: list[str]) -> int:
    if not argv or argv[0] not in FIGURES:
        print(__doc__)
        return 2
    paths = FIGURES[argv[0]](argv[1:])
    print("written: " + ", ".join(str(p) for p in paths))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
