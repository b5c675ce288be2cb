"""Solver settings: `SolverSettings`, what every solver understands, and `Setting`, a setting
only some solvers take, declared by the module that implements it.

`SolverSettings` holds the NLP tolerance `tol` (mapped to each solver's own option names, see
solvers.casadi_nlp), `max_iter`, and native `options` passed to the solver unchanged. A backend
lists the `Setting`s it takes (`SolverBackend.settings`); solvers.config gathers every
registered backend's into `SolverConfig`, the model a condition's `solver:` validates into.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

from pydantic import BaseModel, ConfigDict, Field
from pydantic.fields import FieldInfo


class SolverSettings(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    tol: float = Field(1e-6, gt=0)
    max_iter: int = Field(1000, gt=0)
    options: dict[str, Any] = {}


@dataclass(frozen=True)
class Setting:
    """A setting some solvers take: its `name`, type `annotation` and pydantic `field` (the
    default and a description); `check(config)` raises ValueError for values that clash with
    the config's other settings (None: none do)."""

    name: str
    annotation: Any
    field: FieldInfo
    check: Callable | None = None

    @property
    def default(self):
        return self.field.default
