"""Solver registry: backends keyed by name, each telling whether it can run on this machine.

A backend registers itself at import time with the problem kind it solves ('nlp' or 'miqp').
`get_solver` fails with the list of known names for an unknown name, and with the reason for a
known but unavailable one (missing optional package, licence), before any trial runs.
"""
from __future__ import annotations

import importlib
import pkgutil
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Callable

from solvers.settings import optional_settings_used


class UnknownSolver(KeyError):
    """The name is not a registered solver."""


class SolverUnavailable(RuntimeError):
    """The solver is known but cannot run here (missing package, plugin or licence)."""


@dataclass(frozen=True)
class SolverBackend:
    """A named backend: `solve(problem, options, time_limit_s) -> SolveResult`."""

    name: str
    problem_kind: str
    solve: Callable
    availability: Callable[[], str | None]  # None if available, else the reason it is not
    optional_settings: frozenset[str] = frozenset()  # of solvers.result.OPTIONAL_SETTINGS
    # why the solver refuses a SolverSettings' native options (None if it takes them), checked
    # against its own option list; None: the backend has no list to check against
    check_options: Callable | None = None
    # called before each trial: drops whatever would make one trial's result depend on the
    # trials the process ran before (None: the backend keeps no such state)
    start_trial: Callable[[], None] | None = None
    quiet_options: dict = field(default_factory=dict)  # native options that turn its log off


_REGISTRY: dict[str, SolverBackend] = {}


def register(backend: SolverBackend) -> None:
    _REGISTRY[backend.name] = backend


def known_solvers() -> list[str]:
    _load_backends()
    return sorted(_REGISTRY)


def unavailable_reason(name: str) -> str | None:
    """None if `name` can run here, else why not. Raises UnknownSolver for unknown names."""
    return get_backend(name).availability()


def get_backend(name: str) -> SolverBackend:
    _load_backends()
    if name not in _REGISTRY:
        raise UnknownSolver(f"unknown solver {name!r}; known solvers: {', '.join(sorted(_REGISTRY))}")
    return _REGISTRY[name]


def get_solver(name: str) -> SolverBackend:
    """The backend `name`, checked to be available here."""
    backend = get_backend(name)
    reason = backend.availability()
    if reason is not None:
        raise SolverUnavailable(f"solver {name!r} is unavailable here: {reason}")
    return backend


_REFUSALS = {  # why a backend without the setting refuses it; default: who supports it
    "objective_scaling": "objective_scaling is for solvers without their own ({users}); "
                         "{name!r} scales the objective itself or solves no NLP",
}


def check_optional_settings(name: str, settings) -> None:
    """Raise ValueError if `settings` (SolverSettings or a solver config) uses an optional
    setting that backend `name` does not support, naming the backends that do."""
    backend = get_backend(name)
    for key in optional_settings_used(settings):
        if key not in backend.optional_settings:
            users = ", ".join(repr(n) for n, b in sorted(_REGISTRY.items())
                              if key in b.optional_settings)
            template = _REFUSALS.get(key, "{key} {value!r} is supported by solver {users} only, "
                                          "not {name!r}")
            raise ValueError(template.format(key=key, value=getattr(settings, key), users=users,
                                             name=name))


def start_trial() -> None:
    """Tell every backend a new trial begins (see SolverBackend.start_trial)."""
    _load_backends()
    for backend in _REGISTRY.values():
        if backend.start_trial is not None:
            backend.start_trial()


_BROKEN: dict[str, str] = {}  # solver modules that failed to import, with the error


def broken_modules() -> dict[str, str]:
    _load_backends()
    return dict(_BROKEN)


@lru_cache(maxsize=1)
def _load_backends() -> None:
    """Import every module of the solvers package: the backend modules register themselves
    (a new backend is one new module). Optional packages are imported lazily inside each
    backend, so a missing one makes that backend unavailable, not this import fail."""
    import solvers
    for mod in pkgutil.iter_modules(solvers.__path__, "solvers."):
        try:
            importlib.import_module(mod.name)
        except Exception as exc:  # listed by `pipeline list`
            _BROKEN[mod.name] = f"{type(exc).__name__}: {exc}"
