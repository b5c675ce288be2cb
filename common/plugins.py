"""Plug-in registries: task kinds, formulation kinds and plant kinds register themselves.

A plug-in is an entry with a `name` and an `availability()` (None if it can run here, else
why not), registered by the module that defines it when that module is imported. A registry
finds its plug-ins by importing every module of its packages, so a new kind is one new module
in one of them and no central table changes. A module that fails to import is remembered with
its error and listed as unavailable, never silently dropped.
"""
from __future__ import annotations

import importlib
import pkgutil
from typing import Generic, Protocol, TypeVar


class PlugIn(Protocol):
    name: str

    def availability(self) -> str | None: ...


T = TypeVar("T", bound=PlugIn)


class UnknownPlugIn(KeyError):
    """No plug-in of this name is registered; the message lists the known ones."""

    def __str__(self) -> str:
        return str(self.args[0])


class Registry(Generic[T]):
    """Plug-ins of one sort (`what`, e.g. 'task kind'), found in `packages`."""

    def __init__(self, what: str, packages: tuple[str, ...]):
        self.what, self.packages = what, packages
        self._entries: dict[str, T] = {}
        self._broken: dict[str, str] = {}  # module -> why it did not import
        self._discovered = False

    def register(self, entry: T) -> T:
        if entry.name in self._entries and self._entries[entry.name] is not entry:
            raise ValueError(f"{self.what} {entry.name!r} is registered twice")
        self._entries[entry.name] = entry
        return entry

    def _discover(self) -> None:
        if self._discovered:
            return
        self._discovered = True
        for package in self.packages:
            pkg = importlib.import_module(package)
            for mod in pkgutil.walk_packages(pkg.__path__, package + "."):
                try:
                    importlib.import_module(mod.name)
                except Exception as exc:  # a plug-in that cannot load says why
                    self._broken[mod.name] = f"{type(exc).__name__}: {exc}"

    def all(self) -> dict[str, T]:
        self._discover()
        return dict(sorted(self._entries.items()))

    def get(self, name: str) -> T:
        entries = self.all()
        if name not in entries:
            broken = "; ".join(f"{m}: {e}" for m, e in self._broken.items())
            raise UnknownPlugIn(f"unknown {self.what} {name!r}; known: {', '.join(entries)}"
                                + (f" (modules that failed to import: {broken})"
                                   if broken else ""))
        return entries[name]

    def broken(self) -> dict[str, str]:
        """Modules of the plug-in packages that failed to import, with the error."""
        self._discover()
        return dict(self._broken)


def always_available() -> str | None:
    return None
