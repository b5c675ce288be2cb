"""Figures rebuilt from stored rows and trajectories (PNG and PDF under results/).

    python -m pipeline.figures fig3 experiments/fig3_line.yaml experiments/fig3_eight.yaml
    python -m pipeline.figures fig4 experiments/fig3_eight.yaml

Fig. 3: per controller, the distribution of compute time per control step and of tracking
error (line: mean error per episode; eight: error at every control step). Fig. 4(a): the
eight's reference and executed paths per controller.
"""
from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from pipeline.cli import RESULTS  # noqa: E402
from pipeline.config import load_experiment  # noqa: E402
from pipeline.store import load_table  # noqa: E402
from pipeline.tasks.pushing.tracking import control_step_times, tracking_errors  # noqa: E402


def episodes(yaml_path: str) -> tuple[str, dict[str, list[dict]]]:
    """Experiment name and, per condition in YAML order, the stored trajectories."""
    exp = load_experiment(yaml_path)
    out = RESULTS / exp.name
    table = load_table(out)
    per = {}
    for c in exp.conditions:
        rows = table[(table.condition == c.name) & table.trajectory_file.notna()]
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


def main(argv: list[str]) -> int:
    if not argv or argv[0] not in ("fig3", "fig4"):
        print(__doc__)
        return 2
    paths = fig3(*argv[1:3]) if argv[0] == "fig3" else fig4(argv[1])
    print("written: " + ", ".join(str(p) for p in paths))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
