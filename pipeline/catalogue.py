"""`python -m pipeline list`: every registered plug-in, whether it can run here and why not."""
from __future__ import annotations

from formulations.registry import FORMULATIONS
from pipeline.tasks.registry import TASKS
from plants.registry import PLANTS
from solvers.registry import broken_modules, get_backend, known_solvers


def _status(reason: str | None) -> str:
    return "available" if reason is None else f"UNAVAILABLE: {reason}"


def catalogue() -> str:
    """A text listing, one line per plug-in, grouped by sort."""
    lines = ["task kinds:"]
    for k in TASKS.all().values():
        lines.append(f"  {k.name:<14} formulations: {', '.join(sorted(k.formulations))}; "
                     f"{'episodes; ' if k.episodes else ''}"
                     + "".join(f"commands: {', '.join(n for n, _ in k.commands)}; "
                               for _ in k.commands[:1])
                     + "".join(f"run flags: {', '.join(f.flag for f in k.run_flags)}; "
                               for _ in k.run_flags[:1])
                     + _status(k.availability()))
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
