"""Provenance of a run: code version, package versions, CPU, date; and the code hash that
keys the trial cache."""
from __future__ import annotations

import datetime as dt
import hashlib
import importlib.metadata as md
import platform
import subprocess
from functools import lru_cache
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CODE_DIRS = ("pipeline", "formulations", "solvers")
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


@lru_cache(maxsize=1)
def code_hash() -> str:
    """sha256 over the project's source files (paths and contents) and the package versions."""
    h = hashlib.sha256()
    for d in CODE_DIRS:
        for f in sorted((ROOT / d).rglob("*")):
            if f.is_file() and "__pycache__" not in f.parts and f.suffix in (".py", ".xml", ".urdf"):
                h.update(str(f.relative_to(ROOT)).encode())
                h.update(f.read_bytes())
    h.update(repr(sorted(package_versions().items())).encode())
    return h.hexdigest()


def utc_now() -> str:
    return dt.datetime.now(dt.timezone.utc).isoformat(timespec="seconds")


def git_commit() -> str:
    try:
        sha = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True,
                             text=True, timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--", *CODE_DIRS], cwd=ROOT,
                               capture_output=True, text=True, timeout=10).stdout.strip()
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
