"""Plant kinds: the worlds a plan or a controller is judged in, registered by their modules.

A kind declares its config schema (`kind: Literal[name]`), the `world` it simulates or drives
(the task kinds that take it ask for theirs: 'pusher_slider'), `make(cfg, params, x0,
slip_threshold) -> Plant` (see plants.base) and its availability.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from common.plugins import Registry, always_available


@dataclass(frozen=True)
class PlantKind:
    name: str
    config: type
    world: str
    make: Callable
    availability: Callable[[], str | None] = always_available


PLANTS: Registry[PlantKind] = Registry("plant kind", ("plants",))


def plant_configs(world: str) -> tuple[type, ...]:
    """The config schemas of the plant kinds of `world` (for a task's `plant:` union)."""
    return tuple(k.config for k in PLANTS.all().values() if k.world == world)
