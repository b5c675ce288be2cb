"""Solver registry: backends keyed by name, each telling whether it can run on this machine.

A backend registers itself at import time (common.plugins: a new backend is one new module
in solvers/) with the problem kind it solves ('nlp' or 'miqp') and the settings it takes.
`get_solver` fails with the list of known names for an unknown name, and with the reason for a
known but unavailable one (missing optional package, licence), before any trial runs.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

from common.plugins import Registry, UnknownPlugIn
from solvers.settings import Setting


class SolverUnavailable(RuntimeError):
    """The solver is known but cannot run here (missing package, plugin or licence)."""


UnknownSolver = UnknownPlugIn  # the name is not a registered solver


@dataclass(frozen=True)
class SolverBackend:
    """A named backend: `solve(problem, config, time_limit_s) -> SolveResult`, with `config` a
    solvers.config.SolverConfig."""

    name: str
    problem_kind: str
    solve: Callable
    availability: Callable[[], str | None]  # None if available, else the reason it is not
    settings: tuple[Setting, ...] = ()  # the settings beyond SolverSettings' that it takes
    # why the solver refuses a config's native options (None if it takes them), checked
    # against its own option list; None: the backend has no list to check against
    check_options: Callable | None = None
    # called before each trial: drops whatever would make one trial's result depend on the
    # trials the process ran before (None: the backend keeps no such state)
    start_trial: Callable[[], None] | None = None
    quiet_options: dict = field(default_factory=dict)  # native options that turn its log off


SOLVERS: Registry[SolverBackend] = Registry("solver", ("solvers",))
register = SOLVERS.register


def known_solvers() -> list[str]:
    return list(SOLVERS.all())


def unavailable_reason(name: str) -> str | None:
    """None if `name` can run here, else why not. Raises UnknownSolver for unknown names."""
    return get_backend(name).availability()


def get_backend(name: str) -> SolverBackend:
    return SOLVERS.get(name)


def get_solver(name: str) -> SolverBackend:
    """The backend `name`, checked to be available here."""
    backend = get_backend(name)
    reason = backend.availability()
    if reason is not None:
        raise SolverUnavailable(f"solver {name!r} is unavailable here: {reason}")
    return backend


def start_trial() -> None:
    """Tell every backend a new trial begins (see SolverBackend.start_trial)."""
    for backend in SOLVERS.all().values():
        if backend.start_trial is not None:
            backend.start_trial()


def broken_modules() -> dict[str, str]:
    """Solver modules that failed to import, with the error (`pipeline list` shows them)."""
    return SOLVERS.broken()
