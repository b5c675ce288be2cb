"""A reference ships the trajectory fields its figures draw, only from the run that made its
rows (pipeline.figure_trajectories through pipeline.reference)."""
import numpy as np
import pytest
import yaml

from conftest import DATA
from pipeline import figure_trajectories
from pipeline.config import load_experiment
from pipeline.reference import add_trajectories, file_hashes, read_manifest, regenerate
from pipeline.runner import run_experiment


@pytest.fixture
def drawn(tmp_path, monkeypatch):
    """The probe experiment with a figure that draws its trials' `value`, run (condition ok)."""
    spec = yaml.safe_load((DATA / "probe.yaml").read_text())
    spec["report"] = {"figures": ["probe.png"]}
    path = tmp_path / "probe.yaml"
    path.write_text(yaml.safe_dump(spec))
    monkeypatch.setitem(figure_trajectories.FIELDS, "probe.png", {"value": None})
    run_experiment(load_experiment(path), tmp_path / "fresh" / "probe", only="ok", quiet=True)
    return path


def test_a_reference_ships_the_fields_its_figures_draw(drawn, tmp_path):
    ref = tmp_path / "ref"
    regenerate(drawn, tmp_path / "fresh", ref, "ok", allow_dirty=True)
    shipped = figure_trajectories.shipped_files(ref / "probe")
    assert shipped == [f"trajectories/ok__trial{k:04d}.npz" for k in range(3)]
    with np.load(ref / "probe" / shipped[0]) as f:
        assert list(f) == ["value"] and f["value"].dtype == np.float32
    assert read_manifest(ref / "probe")["files"] == file_hashes(ref / "probe")
    assert set(shipped) <= set(file_hashes(ref / "probe"))
    # regenerating the condition replaces its files, and the manifest still holds
    regenerate(drawn, tmp_path / "fresh", ref, "ok", allow_dirty=True)
    assert figure_trajectories.shipped_files(ref / "probe") == shipped
    assert read_manifest(ref / "probe")["files"] == file_hashes(ref / "probe")


def test_trajectories_ship_only_from_the_run_that_made_the_rows(drawn, tmp_path):
    ref = tmp_path / "ref"
    regenerate(drawn, tmp_path / "fresh", ref, "ok", allow_dirty=True)
    add_trajectories(drawn, tmp_path / "fresh", ref, allow_dirty=True)  # the same run: shipped
    fresh = tmp_path / "fresh" / "probe" / "trajectories" / "ok__trial0001.npz"
    np.savez(fresh, value=np.array([0.5]))   # another run's file under the same name
    with pytest.raises(figure_trajectories.TrajectoryRefused,
                       match="ok__trial0001.npz: not the file its row recorded"):
        add_trajectories(drawn, tmp_path / "fresh", ref, allow_dirty=True)


def test_a_drawn_path_is_thinned_to_its_samples_and_keeps_its_last():
    path = np.arange(3 * 5001.0).reshape(3, 5001)
    thin = figure_trajectories._thinned(path, 2000)
    assert thin.shape[1] <= 2001 and thin[:, 0] == pytest.approx(path[:, 0])
    assert thin[:, -1] == pytest.approx(path[:, -1])
    assert figure_trajectories._thinned(path, None) is path
    assert figure_trajectories.fields_for(["fig3.png", "fig5.png"])["x_ref"] is None  # all
    assert figure_trajectories.fields_for(["fig5.png"])["block_true"] == 2000
