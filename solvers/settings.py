"""Solver settings: the one definition the YAML's `solver:` mapping validates into and every
backend reads.

`SolverSettings` holds what backends read: the NLP tolerance `tol` (mapped to each solver's
own option names, see solvers.casadi_nlp), `max_iter`, the relative MIP gap `mip_gap`, `jit`
(CasADi solvers compile the problem's functions with gcc -O3), and native `options` passed to
the solver unchanged. Some backends support more (`SolverBackend.optional_settings`): the SQP
solver's `hessian` ('exact', or 'gauss_newton': the cost's Hessian alone) and
`real_time_iteration` (stopping at `max_iter` is a success with the last iterate, a fixed number
of iterations per control step), and for solvers without NLP scaling of their own
`objective_scaling` ('gradient': IPOPT's gradient-based rule, see
solvers.casadi_nlp.objective_scale), for IPOPT and SNOPT `derivatives` ('compiled_stages':
the derivatives assembled from one stage's compiled ones, see solvers.compiled_stages), and for
SNOPT `constraint_block_columns` (how the constraint is cut for Drake, see solvers.snopt_blocks).
`SolverConfig` adds the registered solver's `name`.
"""
from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator


class SolverSettings(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    tol: float = Field(1e-6, gt=0)
    max_iter: int = Field(1000, gt=0)
    mip_gap: float = Field(1e-4, ge=0)
    jit: bool = False
    hessian: Literal["exact", "gauss_newton"] = Field(
        "exact", description="sqp only: 'gauss_newton' uses the cost's Hessian alone")
    real_time_iteration: bool = Field(
        False, description="sqp only: stopping at max_iter is a success (last iterate used)")
    objective_scaling: Literal["none", "gradient"] = Field(
        "none", description="fatrop and sqp: 'gradient' scales the objective by IPOPT's "
        "gradient-based rule, which those solvers lack")
    derivatives: Literal["symbolic", "compiled_stages"] = Field(
        "symbolic", description="ipopt and snopt: 'compiled_stages' assembles the problem's "
        "derivatives from one stage's, compiled (solvers.compiled_stages)")
    constraint_block_columns: int = Field(
        0, ge=0, description="snopt only: the constraint handed to Drake in contiguous row "
        "blocks, each bound to the columns its rows use, at most this many (or the widest "
        "row's); 0: one block over every column (solvers.snopt_blocks)")
    options: dict[str, Any] = {}

    @model_validator(mode="after")
    def _one_compilation(self):
        if self.jit and self.derivatives == "compiled_stages":
            raise ValueError("jit and derivatives: compiled_stages both compile the problem; "
                             "choose one")
        return self


# settings only some backends support (SolverBackend.optional_settings), with their defaults
OPTIONAL_SETTINGS = {name: SolverSettings.model_fields[name].default
                     for name in ("hessian", "real_time_iteration", "objective_scaling",
                                 "derivatives", "constraint_block_columns")}


def optional_settings_used(settings: SolverSettings) -> list[str]:
    """The optional settings that `settings` moves away from their defaults."""
    return [k for k, default in OPTIONAL_SETTINGS.items() if getattr(settings, k) != default]


class SolverConfig(SolverSettings):
    """A registered solver by `name` with its settings, as a condition states them."""

    name: str

    @field_validator("name")
    @classmethod
    def _known(cls, v: str) -> str:
        from solvers.registry import known_solvers
        if v not in known_solvers():
            raise ValueError(f"unknown solver {v!r}; known solvers: {', '.join(known_solvers())}")
        return v

    @model_validator(mode="after")
    def _optional_settings_supported(self):
        from solvers.registry import check_optional_settings
        check_optional_settings(self.name, self)
        return self
