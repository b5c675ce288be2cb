"""The hardware trials in the paper's layout (pipeline.figures paths): one panel per declared
(the paper's controller, the project's best) pair, every trial's panel as a file of its own,
the title clear of the panels."""
import numpy as np
import pytest
import pandas as pd
from PIL import Image

from conftest import ROOT
from pipeline import figures
from pipeline.config import load_experiment


def _stored_trial(out, cond: str, stopped: bool) -> dict:
    """A hardware trial's row and trajectory file as the hardware task kind stores them: the
    block going round the circle's reference, 2 mm outside it, stopped half way if `stopped`."""
    t = np.linspace(0, 2 * np.pi, 400)
    ref = np.stack([0.15 * np.sin(t), 0.15 - 0.15 * np.cos(t), t, 0 * t])
    block = ref[:3] * [[1.0135], [1.0135], [1]]
    if stopped:
        block = block[:, :200]
    (out / "trajectories").mkdir(parents=True, exist_ok=True)
    path = f"trajectories/{cond}__trial0000.npz"
    np.savez(out / path, x_ref=ref, block_true=block, pusher_true=block[:2] - 0.05,
             pushes=np.array([[10.0, 0.1, 0.1, 0.3, 0.0]]))
    return {"condition": cond, "trial": 0, "trajectory_file": path, "status": "completed",
            "success": not stopped, "stops": "5 failed solves in a row" if stopped else "",
            "tracking_error_mean_m": 0.002}


def test_the_paper_layout_draws_each_pair_once_and_every_trial_apart(tmp_path, monkeypatch):
    monkeypatch.setattr(figures, "RESULTS", tmp_path)
    exp = load_experiment(ROOT / "experiments" / "hw_circle.yaml")
    out = tmp_path / exp.name
    rows = [_stored_trial(out, c.name, stopped=c.name.startswith("nlp_stc_pushed"))
            for c in exp.conditions]
    pd.DataFrame(rows).to_parquet(out / "trials.parquet")
    written = figures.paths(["fig5", str(ROOT / "experiments" / "hw_circle.yaml")])
    assert written[:2] == [tmp_path / "fig5.png", tmp_path / "fig5.pdf"]
    width, height = Image.open(tmp_path / "fig5.png").size
    panels = len(exp.report.compare)
    assert panels == 2 and 1000 < width < 2400 and 500 < height < 1200   # reads on a page
    assert sorted(p.name for p in written[2:]) == sorted(
        f"{exp.name}__{c.name}.png" for c in exp.conditions)


def test_the_title_stays_above_the_panels(tmp_path, monkeypatch):
    """Regression: the hardware grid's title was drawn over its first row's panel titles."""
    import matplotlib.pyplot as plt
    monkeypatch.setattr(figures, "RESULTS", tmp_path)
    saved = {}
    monkeypatch.setattr(figures, "_save", lambda fig, name: saved.setdefault(name, fig) and [])
    exp = load_experiment(ROOT / "experiments" / "hw_letters.yaml")
    out = tmp_path / exp.name
    pd.DataFrame([_stored_trial(out, c.name, stopped=False) for c in exp.conditions]).to_parquet(
        out / "trials.parquet")
    figures.paths(["fig6", str(ROOT / "experiments" / "hw_letters.yaml")])
    fig = saved["fig6"]
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    title = fig._suptitle.get_window_extent(renderer)
    tops = [ax.get_tightbbox(renderer).y1 for ax in fig.axes if ax.get_visible()]
    assert len(tops) == 3 and title.y0 >= max(tops)
    plt.close(fig)


@pytest.mark.parametrize("figure, args, size", [
    ("candidates", ["contact_candidates.yaml"], (1500, 400)),
    ("ways", ["table1_contact_activation.yaml", "table1_gap_rate_activation.yaml",
              "table1_closed_loop_activation.yaml", "table1_friction.yaml",
              "table1_gap_rate_friction.yaml", "table1_closed_loop_friction.yaml",
              "table1_friction.yaml", "table1_gap_rate_snopt_friction.yaml", "-"],
     (800, 350)),
    ("fig3", ["fig3_line.yaml", "fig3_eight.yaml"], (1200, 900)),
    ("fig4", ["fig3_eight.yaml"], (1000, 1000)),
    ("paths", ["fig5", "hw_line.yaml", "hw_circle.yaml"], (1500, 500)),
    ("paths", ["fig6", "hw_letters.yaml"], (1500, 500)),
], ids=["candidates", "ways", "fig3", "fig4a", "fig5", "fig6"])
def test_the_paper_figures_render_from_the_shipped_references(
        tmp_path, monkeypatch, figure, args, size):
    """With no fresh run (results/ empty), each figure reads the shipped reference's rows and
    the trajectory fields it ships, and is written at a size that reads on a page."""
    monkeypatch.setattr(figures, "RESULTS", tmp_path)
    written = figures.FIGURES[figure]([str(ROOT / "experiments" / a) if a.endswith(".yaml")
                                       else a for a in args])
    png = next(p for p in written if p.suffix == ".png")
    assert png.parent == tmp_path and all(p.exists() for p in written)
    width, height = Image.open(png).size
    assert width >= size[0] and height >= size[1] and width < 4000 and height < 3000
