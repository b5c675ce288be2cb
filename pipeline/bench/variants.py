"""What the benchmark parts share: the experiments they time, their declared variants and
quiet solver logs.

A variant is a YAML file under experiments/bench/ that extends a shipped experiment and
changes some of its conditions (`condition_changes`); each changed condition is timed beside
the original, named `<condition> (<file stem>)`.
"""
from __future__ import annotations

from pathlib import Path

from pipeline.config import Condition, Experiment, load_experiment
from pipeline.provenance import ROOT
from solvers.registry import get_backend

EXPERIMENTS = ROOT / "experiments"
VARIANTS = EXPERIMENTS / "bench"


def quieted(cond: Condition) -> Condition:
    """The condition with its solvers' console logs off (a log printed inside the timed call
    would be timed with it); each backend names its own quiet options."""
    return cond.model_copy(update={
        key: cfg.model_copy(update={"options": {**cfg.options,
                                                **get_backend(cfg.name).quiet_options}})
        for key, cfg in cond.solver_configs().items()})


def with_variants(base: str) -> tuple[Experiment, list[Condition]]:
    """The experiment `base` (a file name under experiments/) and its conditions followed,
    after each, by the variants of it that experiments/bench/ declares."""
    exp = load_experiment(EXPERIMENTS / base)
    variants: dict[str, list[Condition]] = {}
    for path in sorted(VARIANTS.glob("*.yaml")):
        var = load_experiment(path)
        if _extends(path) != (EXPERIMENTS / base).resolve():
            continue
        for cond in var.conditions:
            if cond != exp.condition(cond.name):
                variants.setdefault(cond.name, []).append(
                    cond.model_copy(update={"name": f"{cond.name} ({path.stem})"}))
    out = []
    for cond in exp.conditions:
        out += [cond, *variants.get(cond.name, [])]
    return exp, out


def _extends(path: Path) -> Path | None:
    import yaml
    parent = (yaml.safe_load(path.read_text()) or {}).get("extends")
    return (path.parent / parent).resolve() if parent else None
