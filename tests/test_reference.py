"""Shipped references match their manifests; `pipeline.reference` regenerates one from a
complete fresh run only, recording the commit and machine."""
import json

import pandas as pd
import pytest

from conftest import DATA, ROOT
import pipeline.reference as reference
from pipeline.config import load_experiment
from pipeline.reference import MANIFEST, ReferenceRefused, file_hashes, regenerate
from pipeline.runner import run_experiment
from pipeline.store import load_table

PROBE = DATA / "probe.yaml"
SHIPPED = sorted(p for p in (ROOT / "results" / "reference").iterdir() if p.is_dir())


@pytest.mark.parametrize("folder", SHIPPED, ids=[p.name for p in SHIPPED])
def test_shipped_reference_matches_its_manifest(folder):
    manifest = json.loads((folder / MANIFEST).read_text())
    assert manifest["experiment"] == folder.name and manifest["history"]
    assert file_hashes(folder) == manifest["files"], \
        "results/reference/ changed outside make reference"


@pytest.fixture
def fresh(tmp_path):
    exp = load_experiment(PROBE)
    run_experiment(exp, tmp_path / "fresh" / "probe", only="[or]*", quiet=True)
    return tmp_path / "fresh"


def test_regenerates_with_manifest_and_merges_by_condition(fresh, tmp_path):
    ref = tmp_path / "ref"
    for only in ("ok", "raises"):
        regenerate(PROBE, fresh, ref, only, allow_dirty=True)
    table = load_table(ref / "probe")
    assert sorted(set(table.condition)) == ["ok", "raises"] and len(table) == 6
    manifest = json.loads((ref / "probe" / MANIFEST).read_text())
    assert [h["conditions"] for h in manifest["history"]] == [["ok"], ["raises"]]
    assert {"commit", "machine", "date", "code_hash"} <= set(manifest["history"][-1])
    assert manifest["files"] == file_hashes(ref / "probe")
    # the second regeneration of one condition reports what moved: nothing
    out = regenerate(PROBE, fresh, ref, "ok", allow_dirty=True)
    assert "0 differ" in out and len(load_table(ref / "probe")) == 6


def test_refuses_an_incomplete_run(fresh, tmp_path):
    rows = fresh / "probe" / "trials.parquet"
    df = pd.read_parquet(rows)
    df[df.trial < 2].to_parquet(rows)
    with pytest.raises(ReferenceRefused, match="lacks 1 trials.*ok trial 2"):
        regenerate(PROBE, fresh, tmp_path / "ref", "ok", allow_dirty=True)
    assert not (tmp_path / "ref").exists()


def test_refuses_rows_whose_times_the_machine_starved(fresh, tmp_path):
    """A trial on a CPU for 20% of its wall time (stopped, or sharing its core) keeps its
    outcome in the run's table but not in a reference: its times are not its own
    (regression: such rows once shipped silently, their times inflated by the pause)."""
    rows = fresh / "probe" / "trials.parquet"
    df = pd.read_parquet(rows)
    df["cpu_share"] = [0.2 if (c, t) == ("ok", 1) else 0.97 for c, t in zip(df.condition, df.trial)]
    df.to_parquet(rows)
    with pytest.raises(ReferenceRefused, match=r"1 rows ran starved of CPU.*ok trial 1 \(20%\)"):
        regenerate(PROBE, fresh, tmp_path / "ref", "ok", allow_dirty=True)
    regenerate(PROBE, fresh, tmp_path / "ref", "raises", allow_dirty=True)


def test_a_condition_with_max_trials_ships_its_first_trials_only(fresh, tmp_path):
    """`max_trials: 2` on one condition: the run makes trials 0-1 of it, the others' 0-2,
    and the reference takes that matrix as whole."""
    path = tmp_path / "capped.yaml"
    path.write_text(PROBE.read_text().replace(
        "formulation: {kind: probe, behaviour: raise}",
        "formulation: {kind: probe, behaviour: raise}\n    max_trials: 2"))
    exp = load_experiment(path)
    out = tmp_path / "fresh"
    run_experiment(exp, out / "probe", only="[or]*", quiet=True)
    table = load_table(out / "probe")
    assert table.groupby("condition").size().to_dict() == {"ok": 3, "raises": 2}
    regenerate(path, out, tmp_path / "ref", "[or]*", allow_dirty=True)
    assert len(load_table(tmp_path / "ref" / "probe")) == 5


def test_refuses_uncommitted_code(fresh, tmp_path, monkeypatch):
    monkeypatch.setattr(reference, "uncommitted", lambda paths: " M pipeline/trial.py")
    with pytest.raises(ReferenceRefused, match="commit them first"):
        regenerate(PROBE, fresh, tmp_path / "ref", "ok", allow_dirty=False)


def test_retabulates_from_the_reference_rows_alone(fresh, tmp_path):
    ref = tmp_path / "ref"
    regenerate(PROBE, fresh, ref, "[or]*", allow_dirty=True)
    rows = (ref / "probe" / "trials.parquet").read_bytes()
    (ref / "probe" / "table.md").write_text("made by older report code\n")
    out = reference.retabulate(PROBE, ref, allow_dirty=True)
    assert "changed: table.md" in out
    assert (ref / "probe" / "trials.parquet").read_bytes() == rows
    assert "made by older" not in (ref / "probe" / "table.md").read_text()
    manifest = json.loads((ref / "probe" / MANIFEST).read_text())
    assert manifest["files"] == file_hashes(ref / "probe")
    assert manifest["history"][-1]["retabulated"] and manifest["history"][-1]["rows"] == 6
    assert "changed: none" in reference.retabulate(PROBE, ref, allow_dirty=True)


def test_retabulate_refuses_uncommitted_code(fresh, tmp_path, monkeypatch):
    regenerate(PROBE, fresh, tmp_path / "ref", "[or]*", allow_dirty=True)
    monkeypatch.setattr(reference, "uncommitted", lambda paths: " M pipeline/report.py")
    with pytest.raises(ReferenceRefused, match="commit them first"):
        reference.retabulate(PROBE, tmp_path / "ref", allow_dirty=False)


TABLE1 = [p for p in SHIPPED if p.name.startswith("table1_")]


@pytest.mark.parametrize("folder", TABLE1, ids=[p.name for p in TABLE1])
def test_every_table1_plan_carries_the_impulse_check(folder):
    """Every shipped Table 1 trial that returned a plan reports its impulse consistency
    (pipeline.tasks.arm_impulses); only a trial killed at its time limit has none."""
    rows = load_table(folder)
    assert "impulse_consistent" in rows, "made before the impulse check: rerun it"
    missing = rows[rows.impulse_consistent.isna() & (rows.status != "timeout")]
    assert missing.empty, missing[["condition", "trial", "status"]].to_string()
