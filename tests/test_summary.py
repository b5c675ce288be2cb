"""results/REPORT.md: one section per experiment, figures linked beside their own experiments."""
from conftest import DATA
from pipeline import summary
from pipeline.config import load_experiment
from pipeline.runner import run_experiment


def test_figures_are_linked_only_beside_the_experiments_they_are_drawn_from(tmp_path, monkeypatch):
    # regression: fig3.png and fig4a.png were linked beside every experiment named fig3_*,
    # the MuJoCo and study variants included, which the figures do not show; an experiment
    # declares its figures (report.figures), and its variants do not inherit them
    monkeypatch.setattr(summary, "RESULTS", tmp_path)
    (tmp_path / "fig3.png").write_bytes(b"")
    (tmp_path / "fig4a.png").write_bytes(b"")
    (tmp_path / "fig3_eight.yaml").write_text((DATA / "qs_small.yaml").read_text().replace(
        "name: qs_small", "name: fig3_eight").replace(
        "report: {baseline: cc-ipopt}", "report: {baseline: cc-ipopt, figures: [fig3.png, fig4a.png]}"))
    (tmp_path / "fig3_eight_mujoco.yaml").write_text("extends: fig3_eight.yaml\n"
                                                     "name: fig3_eight_mujoco\n")
    for name in ("fig3_eight", "fig3_eight_mujoco"):
        run_experiment(load_experiment(tmp_path / f"{name}.yaml"), tmp_path / name, only="cc-*",
                       trial=0, quiet=True)
    eight = "\n".join(summary.section(str(tmp_path / "fig3_eight.yaml")))
    mujoco = "\n".join(summary.section(str(tmp_path / "fig3_eight_mujoco.yaml")))
    assert "[fig3.png](fig3.png)" in eight and "[fig4a.png](fig4a.png)" in eight
    assert "fig3.png" not in mujoco and "fig4a.png" not in mujoco
