"""Trial rows on disk: one Arrow file per finished trial, consolidated into one Parquet table.

`results/<experiment>/rows/<key>.arrow` is written atomically (temp file + rename) the
moment a trial finishes, so an interrupted run (Ctrl-C, kill -9) loses nothing that finished.
`results/<experiment>/trials.parquet` is the consolidated table, rebuilt from the rows.
A trial's key hashes its resolved parameters and the code hash (pipeline.provenance).
A row file that cannot be read (truncated, overwritten) is moved aside to `rows/damaged/`
by `set_aside_damaged`, so the run recomputes it.
"""
from __future__ import annotations

import hashlib
import json
import os
import time
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.feather as feather

from pipeline.provenance import code_hash
from pipeline.statuses import RETRIED
from pipeline.trial import file_intact

TABLE = "trials.parquet"
DAMAGED = "damaged"


class UnreadableResults(RuntimeError):
    """A results file that cannot be read; the message names it and the remedy."""


class ResultsMissing(UnreadableResults):
    """The experiment has not been run into this folder."""


def trial_key(params: dict) -> str:
    """Content hash of a trial's resolved parameters and of the code that computes it."""
    blob = json.dumps(params, sort_keys=True, default=str) + code_hash()
    return hashlib.sha256(blob.encode()).hexdigest()[:24]


class Store:
    """The rows of one experiment under `root` (results/<experiment> by default)."""

    def __init__(self, root: Path):
        self.root = Path(root)
        self.rows_dir = self.root / "rows"

    def _path(self, key: str) -> Path:
        return self.rows_dir / f"{key}.arrow"

    def has(self, key: str) -> bool:
        return self._path(key).exists()

    def reusable(self, key: str) -> bool:
        """Whether the stored row of `key` stands for its trial: it exists, it is no retried
        status (the machine's doing or a Ctrl-C, pipeline.trial.RETRIED) and every file it
        names is there with the sha256 it recorded."""
        if not self.has(key):
            return False
        try:
            row = feather.read_table(self._path(key), columns=None).to_pylist()[0]
        except (OSError, ValueError, pa.ArrowException, IndexError):
            return False
        if row.get("status") in RETRIED:
            return False
        return all(file_intact(self.root, row, name)
                   for name in json.loads(row.get("files_sha256") or "{}"))

    def set_aside_damaged(self, keys: list[str]) -> list[Path]:
        """Move the stored rows of `keys` that cannot be read to rows/damaged/ (stamped with
        the time, never overwritten); return where they went."""
        moved = []
        for key in keys:
            path = self._path(key)
            if not path.exists():
                continue
            try:
                table = feather.read_table(path)
                if table.num_rows != 1:
                    raise ValueError(f"{table.num_rows} rows")
            except (OSError, ValueError, pa.ArrowException):
                aside = self.rows_dir / DAMAGED / f"{key}.{time.strftime('%Y%m%dT%H%M%S')}.arrow"
                aside.parent.mkdir(exist_ok=True)
                os.replace(path, aside)
                moved.append(aside)
        return moved

    def put(self, key: str, row: dict) -> None:
        self.rows_dir.mkdir(parents=True, exist_ok=True)
        tmp = self.rows_dir / f".{key}.{os.getpid()}.tmp"
        feather.write_feather(pa.Table.from_pylist([row]), tmp, compression="uncompressed")
        os.replace(tmp, self._path(key))

    def rows(self, keys: list[str] | None = None) -> pd.DataFrame:
        """Rows for `keys` (all stored rows if None)."""
        if keys is None:
            files = sorted(self.rows_dir.glob("*.arrow")) if self.rows_dir.exists() else []
        else:
            files = [self._path(k) for k in keys if self.has(k)]
        if not files:
            return pd.DataFrame()
        # one Arrow concatenation (columns missing from a row become nulls), then one
        # conversion: ten times faster than concatenating a DataFrame per row
        tables = [_read_row(f) for f in files]
        return pa.concat_tables(tables, promote_options="permissive").to_pandas()

    def consolidate(self, keys: list[str]) -> Path:
        """Write the table of `keys`' rows (this run's matrix) to trials.parquet atomically."""
        df = self.rows(keys)
        if not df.empty:
            df = df.sort_values(["condition", "trial"], kind="stable").reset_index(drop=True)
        path = self.root / TABLE
        self.root.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp")
        df.to_parquet(tmp, index=False)
        os.replace(tmp, path)
        return path


def _read_row(path: Path) -> pa.Table:
    try:
        return feather.read_table(path)
    except (OSError, ValueError, pa.ArrowException) as exc:
        raise UnreadableResults(f"{path} cannot be read ({exc}); run the experiment again: "
                                "it moves the file aside and recomputes the trial") from None


def load_table(root: Path) -> pd.DataFrame:
    """The consolidated table of an experiment directory."""
    path = Path(root) / TABLE
    if not path.exists():
        raise ResultsMissing(f"{path} does not exist: run the experiment first "
                                "(python -m pipeline run EXPERIMENT.yaml)")
    try:
        return pd.read_parquet(path)
    except (OSError, ValueError, pa.ArrowException) as exc:
        raise UnreadableResults(f"{path} cannot be read ({str(exc).splitlines()[0]}); "
                                "python -m pipeline run EXPERIMENT.yaml rebuilds it from the "
                                "stored rows") from None
