"""Formulation kinds: what a condition's `formulation:` names, registered by the module that
transcribes it.

A kind declares its config schema (with `kind: Literal[name]`), the problem kind it builds
('nlp', 'miqp', or 'none' for a task that solves nothing), `build` (the problem for one solve;
the signature is the one its task kinds call, e.g. `formulations.pusher_slider.nlp.build`),
`plan` (a solution vector -> the named trajectories its tasks use), a `label` for tables,
`check(formulation, task)` for values that must agree with the task's (raise ValueError
naming both keys), and `reads_nominal(formulation)`: whether a tracking build uses the nominal
inputs (the controller computes them only then, and for an episode's first guess).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from common.plugins import Registry, always_available


@dataclass(frozen=True)
class FormulationKind:
    name: str
    config: type
    problem_kind: str
    build: Callable | None = None
    plan: Callable | None = None
    label: Callable = lambda cfg: cfg.kind
    check: Callable | None = None
    reads_nominal: Callable = lambda cfg: True
    availability: Callable[[], str | None] = always_available


# task modules may bring a formulation kind of their own (the probe task does)
FORMULATIONS: Registry[FormulationKind] = Registry("formulation kind",
                                                   ("formulations", "pipeline.tasks"))
