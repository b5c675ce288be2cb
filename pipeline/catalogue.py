"""`python -m pipeline list`: every registered plug-in, whether it can run here and why not."""
from __future__ import annotations

from formulations.registry import FORMULATIONS
from pipeline.tasks.registry import TASKS
from plants.registry import PLANTS
from solvers.registry import broken_modules, get_backend, known_solvers


def _status(reason: str | None) -> str:
    return "available" if reason is None else f"UNAVAILABLE: {reason}"


def _extras(kind) -> str:
    """A task kind's own commands and run flags, as 'commands: a, b; run flags: --x; '."""
    parts = [("commands", [n for n, _ in kind.commands]),
             ("run flags", [f.flag for f in kind.run_flags])]
    return "".join(f"{label}: {', '.join(names)}; " for label, names in parts if names)


def catalogue() -> str:
    """A text listing, one line per plug-in, grouped by sort."""
    lines = ["task kinds:"]
    for k in TASKS.all().values():
        lines.append(f"  {k.name:<14} formulations: {', '.join(sorted(k.formulations))}; "
                     f"{'episodes; ' if k.episodes else ''}{_extras(k)}"
                     f"{_status(k.availability())}")
    lines.append("formulation kinds:")
    for k in FORMULATIONS.all().values():
        lines.append(f"  {k.name:<14} builds {k.problem_kind} problems; "
                     f"{_status(k.availability())}")
    lines.append("solvers:")
    for name in known_solvers():
        backend = get_backend(name)
        lines.append(f"  {name:<14} solves {backend.problem_kind} problems; "
                     f"{_status(backend.availability())}")
    lines.append("plant kinds:")
    for k in PLANTS.all().values():
        lines.append(f"  {k.name:<14} world: {k.world}; {_status(k.availability())}")
    broken = {**TASKS.broken(), **FORMULATIONS.broken(), **PLANTS.broken(), **broken_modules()}
    if broken:
        lines.append("modules that failed to import (their plug-ins are missing):")
        lines += [f"  {m}: {why}" for m, why in broken.items()]
    return "\n".join(lines)
