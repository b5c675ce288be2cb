"""Trial rows on disk: one Arrow file per finished trial, consolidated into one Parquet table.

`results/<experiment>/rows/<key>.arrow` is written atomically (temp file + rename) the
moment a trial finishes, so an interrupted run (Ctrl-C, kill -9) loses nothing that finished.
`results/<experiment>/trials.parquet` is the consolidated table, rebuilt from the rows.
A trial's key hashes its resolved parameters and the code hash (pipeline.provenance).
"""
from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.feather as feather

from pipeline.provenance import code_hash

TABLE = "trials.parquet"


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
        tables = [feather.read_table(f) for f in files]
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


def load_table(root: Path) -> pd.DataFrame:
    """The consolidated table of an experiment directory."""
    path = Path(root) / TABLE
    if not path.exists():
        raise FileNotFoundError(f"{path} does not exist: run the experiment first")
    return pd.read_parquet(path)
