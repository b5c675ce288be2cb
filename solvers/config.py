"""`SolverConfig`, what a condition's `solver:` mapping validates into: a registered solver by
`name`, the settings every solver understands (solvers.settings.SolverSettings), and every
setting some registered backend takes (solvers.settings.Setting, declared by the module that
implements it), each at its default unless given. A setting moved from its default on a solver
that does not take it is refused, naming the solvers that do.

The model is built on first use (`from solvers.config import SolverConfig`), after every
backend has registered.
"""
from __future__ import annotations

from functools import lru_cache

from pydantic import create_model, field_validator, model_validator

from solvers.registry import SOLVERS, get_backend, known_solvers
from solvers.settings import Setting, SolverSettings

_REFUSALS = {  # why a backend without the setting refuses it; default: who takes it
    "objective_scaling": "objective_scaling is for solvers without their own ({users}); "
                         "{name!r} scales the objective itself or solves no NLP",
}


def declared_settings() -> dict[str, Setting]:
    """Every registered backend's settings by name; two backends share a setting by listing
    the same declaration."""
    out: dict[str, Setting] = {}
    for backend in SOLVERS.all().values():
        for setting in backend.settings:
            if out.setdefault(setting.name, setting) is not setting:
                raise ValueError(f"solver setting {setting.name!r} is declared twice (solver "
                                 f"{backend.name!r} declares its own); share one declaration")
    return out


class _Config(SolverSettings):
    name: str

    @field_validator("name")
    @classmethod
    def _known(cls, v: str) -> str:
        if v not in known_solvers():
            raise ValueError(f"unknown solver {v!r}; known solvers: {', '.join(known_solvers())}")
        return v

    @model_validator(mode="after")
    def _settings_taken(self):
        """Refuse a setting the solver does not take; run each taken setting's own check."""
        taken = {s.name for s in get_backend(self.name).settings}
        for setting in declared_settings().values():
            if setting.name in taken:
                if setting.check is not None:
                    setting.check(self)
                continue
            if getattr(self, setting.name) != setting.default:
                users = ", ".join(repr(n) for n, b in SOLVERS.all().items()
                                  if setting in b.settings)
                template = _REFUSALS.get(setting.name, "{key} {value!r} is supported by solver "
                                                       "{users} only, not {name!r}")
                raise ValueError(template.format(key=setting.name, users=users, name=self.name,
                                                 value=getattr(self, setting.name)))
        return self


@lru_cache(maxsize=1)
def solver_config() -> type[_Config]:
    fields = {name: (s.annotation, s.field) for name, s in declared_settings().items()}
    return create_model("SolverConfig", __base__=_Config, __module__=__name__,
                        __doc__="A registered solver by `name` with its settings, as a "
                                "condition states them (solvers.config).", **fields)


def __getattr__(name: str):
    if name == "SolverConfig":
        return solver_config()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
