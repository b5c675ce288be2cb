"""Provenance of a run: code version, package versions, CPU, date; and the code hash that
keys the trial cache."""
from __future__ import annotations

import datetime as dt
import hashlib
import importlib.metadata as md
import platform
import subprocess
import tomllib
from functools import lru_cache
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
VERSIONED = ("numpy", "scipy", "casadi", "cvxpy", "osqp", "pyscipopt", "gurobipy", "daqp", "drake",
             "pin", "mujoco", "rerun-sdk", "pandas", "pyarrow", "dask", "distributed")


def package_versions() -> dict[str, str]:
    out = {}
    for name in VERSIONED:
        try:
            out[name] = md.version(name)
        except md.PackageNotFoundError:
            out[name] = "absent"
    return out


def code_folders(root: Path = ROOT) -> list[str]:
    """The project's code folders: the packages pyproject.toml ships ([tool.setuptools]
    packages), so a folder the project adds there is covered without another edit."""
    with open(root / "pyproject.toml", "rb") as f:
        packages = tomllib.load(f)["tool"]["setuptools"]["packages"]
    return sorted({p.split(".")[0] for p in packages})


def code_files(root: Path = ROOT) -> list[Path]:
    """Every file under the code folders, any extension: in a git work tree the tracked files
    and the untracked ones git does not ignore (a new module is covered before it is
    committed; caches and build output are not); elsewhere every file but __pycache__."""
    folders = code_folders(root)
    try:
        listed = subprocess.run(["git", "ls-files", "-z", "--cached", "--others",
                                 "--exclude-standard", "--", *folders], cwd=root,
                                capture_output=True, timeout=30)
    except (OSError, subprocess.SubprocessError):
        listed = None
    if listed is not None and listed.returncode == 0:
        files = [root / p for p in listed.stdout.decode().split("\0") if p]
    else:
        files = [f for d in folders for f in (root / d).rglob("*")
                 if "__pycache__" not in f.parts]
    return sorted({f for f in files if f.is_file()})


@lru_cache(maxsize=None)
def code_hash(root: Path = ROOT) -> str:
    """sha256 over the code files (paths and contents) and the package versions."""
    h = hashlib.sha256()
    for f in code_files(root):
        h.update(f.relative_to(root).as_posix().encode() + b"\0")
        h.update(hashlib.sha256(f.read_bytes()).digest())
    h.update(repr(sorted(package_versions().items())).encode())
    return h.hexdigest()


def file_sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def utc_now() -> str:
    return dt.datetime.now(dt.timezone.utc).isoformat(timespec="seconds")


def git_commit(root: Path = ROOT) -> str:
    try:
        sha = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True,
                             text=True, timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--", *code_folders(root)],
                               cwd=root, capture_output=True, text=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return (sha or "unknown") + ("-dirty" if dirty else "")


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


@lru_cache(maxsize=1)
def run_provenance() -> dict[str, str]:
    """Columns shared by every row of a process (date, executor and worker are per trial)."""
    return {"git_commit": git_commit(), "cpu_model": cpu_model(),
            "python": platform.python_version(), "hostname": platform.node(),
            "code_hash": code_hash(),
            **{f"version_{k.replace('-', '_')}": v for k, v in package_versions().items()}}
