"""The trial cache key covers every file under the code folders (any extension, tracked or not
ignored) and the contents of every data file an experiment names; nothing else."""
import re
import subprocess
import sys

import pytest

from conftest import ROOT
from pipeline.provenance import code_files, code_folders

PY = sys.executable


def run(tree, exp: str) -> tuple[int, int]:
    """(computed, cached) of `pipeline run` on `exp` inside the tree."""
    out = subprocess.run([PY, "-m", "pipeline", "run", exp, "--workers", "1"], cwd=tree,
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr[-2000:]
    m = re.search(r"(\d+) computed, (\d+) cached", out.stdout)
    return int(m.group(1)), int(m.group(2))


def test_code_folders_are_the_packages_pyproject_ships():
    assert code_folders() == ["common", "formulations", "hardware", "pipeline", "plants",
                              "solvers"]
    files = {f.relative_to(ROOT).as_posix() for f in code_files()}
    assert "pipeline/provenance.py" in files
    assert not any("__pycache__" in f for f in files)


@pytest.mark.slow  # real time or a long run: make test-slow
def test_edited_data_file_or_code_asset_recomputes_and_unrelated_files_keep_the_cache(tree):
    exp = "tests/data/path_small.yaml"
    asset = tree / "formulations" / "pusher_slider" / "scene.json"  # not .py, untracked
    asset.write_text('{"table_height_m": 0.0}\n')
    assert run(tree, exp) == (1, 0)
    assert run(tree, exp) == (0, 1)
    waypoints = tree / "tests" / "data" / "paths" / "hook.csv"
    waypoints.write_text(waypoints.read_text().replace("0.17,0.03", "0.17,0.02"))
    assert run(tree, exp) == (1, 0), "an edited data file the experiment names"
    asset.write_text('{"table_height_m": 0.01}\n')
    assert run(tree, exp) == (1, 0), "an edited non-Python file in a code folder"
    (tree / "docs").mkdir(exist_ok=True)
    (tree / "docs" / "notes.md").write_text("nothing loads this\n")
    (tree / "tests" / "data" / "paths" / "unused.csv").write_text("x_m,y_m\n0,0\n1,0\n")
    (tree / "formulations" / "__pycache__").mkdir(exist_ok=True)
    (tree / "formulations" / "__pycache__" / "junk.pyc").write_bytes(b"ignored by git")
    assert run(tree, exp) == (0, 1), "files that nothing loads"


def test_new_code_folder_in_pyproject_is_covered(tree):
    (tree / "rig").mkdir()
    (tree / "rig" / "__init__.py").write_text("")
    pyproject = tree / "pyproject.toml"
    pyproject.write_text(pyproject.read_text().replace(
        'packages = ["common", "pipeline", "formulations", "solvers", "plants", "hardware"]',
        'packages = ["common", "pipeline", "formulations", "solvers", "plants", "hardware", '
        '"rig"]'))
    first = code_hash_in(tree)
    (tree / "rig" / "rig.yaml").write_text("rate_hz: 30\n")
    assert code_hash_in(tree) != first


def code_hash_in(tree) -> str:
    code = "from pipeline.provenance import code_hash; print(code_hash())"
    return subprocess.run([PY, "-c", code], cwd=tree, capture_output=True, text=True,
                          check=True).stdout.strip()
