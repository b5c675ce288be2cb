"""Data files an experiment names (paths, models): the `DataFile` field type and the walk that
finds them in a validated condition, so that the trial key hashes their contents.

A `DataFile` is written in the YAML relative to the experiment file's folder. Validated with
the loader's context it is checked to exist and stored relative to the project root (absolute
if outside it), so the resolved condition that reaches a sandbox names the same file from
the root it runs in.
"""
from __future__ import annotations

from pathlib import Path
from typing import Annotated

from pydantic import AfterValidator, BaseModel, ValidationInfo

from pipeline.provenance import ROOT, file_sha256

BASE_DIR = "base_dir"  # validation-context key: the folder relative paths start from


def _resolve(value: str, info: ValidationInfo) -> str:
    base = (info.context or {}).get(BASE_DIR)
    path = Path(value) if base is None else Path(base) / value
    path = path if path.is_absolute() else ROOT / path
    if not path.is_file():
        raise ValueError(f"data file not found: {path}")
    path = path.resolve()
    return path.relative_to(ROOT).as_posix() if path.is_relative_to(ROOT) else str(path)


class _DataFileMarker:
    """Marks a field as a data file (found by `data_files`)."""


DATA_FILE = _DataFileMarker()
DataFile = Annotated[str, AfterValidator(_resolve), DATA_FILE]


def data_path(value: str) -> Path:
    """The file a validated DataFile value names."""
    return ROOT / value


def data_files(model: BaseModel) -> list[str]:
    """Every DataFile value in `model` and the models it holds, in field order."""
    out: list[str] = []
    for name, field in type(model).model_fields.items():
        value = getattr(model, name)
        if any(m is DATA_FILE for m in field.metadata):
            out.append(value)
            continue
        for item in value if isinstance(value, (list, tuple)) else [value]:
            if isinstance(item, BaseModel):
                out += data_files(item)
    return out


def data_file_hashes(model: BaseModel) -> dict[str, str]:
    """{path: sha256 of its contents} for every data file `model` names."""
    return {p: file_sha256(data_path(p)) for p in data_files(model)}
