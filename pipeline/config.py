"""Experiment definitions: YAML -> validated pydantic models, with grids expanded.

An experiment file has `name`, `seed`, `trials`, `time_limit_s`, a `task` (chosen by `kind`),
`conditions` (each names its formulation and solver explicitly) and optional `grids` that
expand into more conditions. A condition may override any task key with a partial `task`
mapping. The task and formulation schemas are those of the registered plug-ins
(pipeline.tasks.registry, formulations.registry); this module holds the loader (extends, grids,
condition_changes, drop_conditions) and the experiment and condition models. Every error names the file, the
key path and what was expected, all at once.
"""
from __future__ import annotations

import copy
import fnmatch
import itertools
import os
import re
from pathlib import Path
from typing import Annotated, Any, Literal, Union

import yaml
from pydantic import Field, ValidationError, model_validator

from formulations.registry import FORMULATIONS, FormulationKind
from common.schema import Strict
from pipeline.data_files import BASE_DIR
from pipeline.tasks.registry import TASKS, TaskKind
from solvers.native_options import refusal
from solvers.registry import get_backend
from solvers.config import SolverConfig


class _Loader(yaml.SafeLoader):
    """PyYAML's safe loader that also reads an exponent without a dot (1e-5) as a number, as
    YAML 1.2 does; YAML 1.1, PyYAML's, reads it as a string."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float", re.compile(r"^[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)[eE][-+]?[0-9]+$"),
    list("-+0123456789."))


def _union(configs) -> Any:
    """The discriminated union (by `kind`) of plug-in config schemas."""
    configs = tuple(configs)
    return Annotated[Union[configs], Field(discriminator="kind")] if len(configs) > 1 \
        else configs[0]


Task = _union(k.config for k in TASKS.all().values())
Formulation = _union(k.config for k in FORMULATIONS.all().values())


class Condition(Strict):
    """One formulation + solver on one task. `initial_solver` (episodes only) solves an
    episode's first problem, the one with no previous solution to shift, before the first
    command: a scheme that iterates only a little per step (real-time iterations) starts
    from that solution; its time is stored apart from the control steps' times."""

    name: str = Field(pattern=r"^[A-Za-z0-9_.+-]+$")
    formulation: Formulation
    solver: SolverConfig | None = None
    initial_solver: SolverConfig | None = None
    task: Task
    max_trials: int | None = Field(None, gt=0, description=(
        "run only the experiment's first K trials (the same goals, 0..K-1): a costly "
        "condition on fewer goals"))

    def trial_count(self, trials: int) -> int:
        """How many of the experiment's `trials` (0..trials-1) this condition runs."""
        return trials if self.max_trials is None else min(trials, self.max_trials)

    def solver_configs(self) -> dict[str, SolverConfig]:
        """The solver configs the condition names, by key ('solver', 'initial_solver')."""
        return {k: v for k, v in (("solver", self.solver), ("initial_solver", self.initial_solver))
                if v is not None}

    @property
    def task_kind(self) -> TaskKind:
        return TASKS.get(self.task.kind)

    @property
    def formulation_kind(self) -> FormulationKind:
        return FORMULATIONS.get(self.formulation.kind)

    @model_validator(mode="after")
    def _compatible(self):
        task, form = self.task_kind, self.formulation_kind
        if form.name not in task.formulations:
            raise ValueError(f"task kind {task.name!r} takes formulation kinds "
                             f"{sorted(task.formulations)}, not {form.name!r}")
        kind = form.problem_kind
        if kind != "none":
            if self.solver is None:
                raise ValueError(f"formulation {form.name!r} needs a solver")
            for key, solver in self.solver_configs().items():
                solver_kind = get_backend(solver.name).problem_kind
                if solver_kind != kind:
                    raise ValueError(f"{key} {solver.name!r} solves {solver_kind} problems but "
                                     f"formulation {form.name!r} is a {kind}")
        if self.initial_solver is not None and not task.episodes:
            episodes = [k.name for k in TASKS.all().values() if k.episodes]
            raise ValueError(f"initial_solver applies to task kinds whose trials are episodes "
                             f"({', '.join(episodes)}), not to {task.name!r}")
        friction = getattr(self.formulation, "friction", None)
        if getattr(friction, "homotopy", ()) and not task.friction_homotopy:
            takes = [k.name for k in TASKS.all().values() if k.friction_homotopy]
            raise ValueError(f"formulation.friction.homotopy applies to task kinds that solve "
                             f"through it ({', '.join(takes)}); {task.name!r} solves once at "
                             f"formulation.friction.eps")
        if form.check is not None:
            form.check(self.formulation, self.task)
        if task.check is not None:
            task.check(self)
        return self


class Claim(Strict):
    """A claim of the paper about two of `Setups.columns`, `better` against `than`: each
    criterion given must hold for the claim to hold. Times are means over the runs the solver
    reports converged (the paper's statistic), success rates over all runs."""

    claim: str
    better: str
    than: str
    time_cut_above: float | None = Field(None, ge=0, lt=1, description=(
        "1 - better's time / than's exceeds this"))
    success_ratio_above: float | None = Field(None, gt=0, description=(
        "better's success rate / than's exceeds this"))
    faster: bool = False
    more_successful: bool = False


class Setups(Strict):
    """The paper's table run several ways: its `columns`, the `report.paper` entry that holds
    each column's published figures (`paper_figures`), and per setup (`rows`, by name) the
    condition that fills each column; `claims` are judged under every setup."""

    columns: list[str]
    paper_figures: list[str]
    rows: dict[str, list[str]]
    claims: list[Claim] = []

    @model_validator(mode="after")
    def _shapes(self):
        n = len(self.columns)
        bad = [k for k, v in {"paper_figures": self.paper_figures, **self.rows}.items()
               if len(v) != n]
        if bad:
            raise ValueError(f"setups: {', '.join(bad)} must name one condition for each of "
                             f"the {n} columns ({', '.join(self.columns)})")
        for c in self.claims:
            unknown = [x for x in (c.better, c.than) if x not in self.columns]
            if unknown:
                raise ValueError(f"setups.claims: {c.claim!r} names {', '.join(unknown)}, not "
                                 f"among the columns: {', '.join(self.columns)}")
        return self

    def conditions(self) -> set[str]:
        """Every condition the setups name."""
        return {c for row in self.rows.values() for c in row}


class ReportConfig(Strict):
    """Report settings: shift of the shifted geometric mean (s), baseline condition of the
    paired tests, task metrics shown as mean, min and max over all trials, the paper's figures,
    and the paper's table under several setups."""

    time_shift_s: float = Field(0.01, gt=0, description="shift of the shifted geometric mean, s")
    metrics: list[str] = []
    baseline: str | None = None
    pairs: list[tuple[str, str]] = Field(
        [], description="further (condition, condition) pairs to test on the same trials")
    layout: str = Field(
        "rows", description="'rows', or a layout of the conditions' task kind drawn after the "
                            "condition table (the arm pushing kind's 'table1': the paper's "
                            "Table 1, conditions as columns)")
    figures: list[str] = Field(
        [], description="the figures (files under results/) drawn from this experiment's "
                        "rows, linked from results/REPORT.md")
    compare: list[tuple[str, str]] = Field(
        [], description="(the paper's controller, the project's best) per panel of the "
                        "experiment's paths in the paper's layout (pipeline.figures paths)")
    paper: dict[str, dict[str, float]] = {}
    paper_note: str = ""
    setups: Setups | None = None


class Experiment(Strict):
    name: str = Field(pattern=r"^[A-Za-z0-9_-]+$")
    description: str = ""
    seed: int
    trials: int = Field(gt=0)
    time_limit_s: float = Field(gt=0)
    conditions: list[Condition]
    report: ReportConfig = ReportConfig()

    @model_validator(mode="after")
    def _unique(self):
        names = [c.name for c in self.conditions]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"condition names must be unique; repeated: {', '.join(dup)}")
        if not names:
            raise ValueError("no conditions: give `conditions` or `grids`")
        if self.report.baseline is not None and self.report.baseline not in names:
            raise ValueError(f"report.baseline {self.report.baseline!r} names no condition; "
                             f"conditions: {', '.join(names)}")
        for key in ("pairs", "compare"):
            unpaired = sorted({n for pair in getattr(self.report, key) for n in pair}
                              - set(names))
            if unpaired:
                raise ValueError(f"report.{key} names {', '.join(map(repr, unpaired))}, not "
                                 f"among the conditions: {', '.join(names)}")
        unknown = sorted(set(self.report.paper) - set(names))
        if unknown:
            raise ValueError(f"report.paper names {', '.join(map(repr, unknown))}, not among "
                             f"the conditions: {', '.join(names)}")
        setups = self.report.setups
        if setups is not None:
            strays = sorted(setups.conditions() - set(names))
            strays += [f"paper_figures {p!r}" for p in setups.paper_figures
                       if p not in self.report.paper]
            if strays:
                raise ValueError(f"report.setups names {', '.join(map(repr, strays))}, not "
                                 f"among the conditions (or report.paper): {', '.join(names)}")
        offered = {m for c in self.conditions for m in c.task_kind.metrics}
        missing = [m for m in self.report.metrics if m not in offered]
        if missing:
            raise ValueError(f"report.metrics names {', '.join(map(repr, missing))}, which the "
                             f"task kinds of these conditions do not record; they record: "
                             f"{', '.join(sorted(offered))}")
        layouts = {"rows"} | {n for c in self.conditions for n, _ in c.task_kind.layouts}
        if self.report.layout not in layouts:
            kinds = sorted({c.task.kind for c in self.conditions})
            raise ValueError(f"report.layout {self.report.layout!r} is not a layout of task kind "
                             f"{', '.join(kinds)}; layouts: {', '.join(sorted(layouts))}")
        return self

    def condition(self, name: str) -> Condition:
        return next(c for c in self.conditions if c.name == name)

    def select(self, pattern: str | None) -> list[Condition]:
        """Conditions whose names match the shell-style `pattern` (all if None)."""
        if pattern is None:
            return list(self.conditions)
        return [c for c in self.conditions if fnmatch.fnmatchcase(c.name, pattern)]


class ConfigError(Exception):
    """A bad experiment file; `errors` lists every problem as 'file: key.path: message'."""

    def __init__(self, errors: list[str]):
        self.errors = errors
        super().__init__("\n".join(errors))


def _deep_merge(base: dict, override: dict) -> dict:
    """`override` on top of `base`, nested dicts merged key by key, except that a dict naming
    another `kind` (another member of a tagged union) replaces the base's dict whole, and a
    key set to null removes the base's key (its default applies)."""
    out = copy.deepcopy(base)
    for k, v in override.items():
        if v is None:
            out.pop(k, None)
            continue
        merge = isinstance(v, dict) and isinstance(out.get(k), dict) \
            and v.get("kind", out[k].get("kind")) == out[k].get("kind")
        out[k] = _deep_merge(out[k], v) if merge else v
    return out


def _set_dotted(d: dict, dotted: str, value: Any) -> None:
    keys = dotted.split(".")
    for k in keys[:-1]:
        d = d.setdefault(k, {})
    d[keys[-1]] = value


def _get_dotted(d: Any, dotted: str) -> Any:
    for k in dotted.split("."):
        if not isinstance(d, dict) or k not in d:
            raise KeyError(dotted)
        d = d[k]
    return d


def _expand_grid(grid: Any, where: str, errors: list[str]) -> list[dict]:
    """A grid {name, base, axes: {dotted.key: [values]}} -> one condition per combination.

    `name` is a template whose {dotted.key} fields are replaced by that key's value in the
    resolved condition (base with the axis values set), e.g. "stc-{solver.name}".
    """
    if not isinstance(grid, dict) or set(grid) - {"name", "base", "axes"} or "axes" not in grid \
            or "name" not in grid:
        errors.append(f"{where}: expected a mapping with keys name, axes and optional base")
        return []
    axes = grid["axes"]
    if not isinstance(axes, dict) or not all(isinstance(v, list) and v for v in axes.values()):
        errors.append(f"{where}.axes: expected a mapping of dotted keys to non-empty lists")
        return []
    out, missing = [], set()
    for combo in itertools.product(*axes.values()):
        cond = copy.deepcopy(grid.get("base") or {})
        for dotted, value in zip(axes, combo):
            _set_dotted(cond, dotted, value)

        def field(m: re.Match, cond=cond) -> str:
            try:
                return str(_get_dotted(cond, m.group(1)))
            except KeyError:
                missing.add(m.group(1))
                return m.group(1)
        cond["name"] = re.sub(r"\{([^}]+)\}", field, grid["name"])
        out.append(cond)
    errors += [f"{where}.name: field {{{k}}} is not a key of the grid's conditions"
               for k in sorted(missing)]
    return out


def _format_loc(loc: tuple, conditions: list) -> str:
    """Key path of a pydantic error; a condition is named by its `name` where it has one."""
    if not loc:
        return "(experiment)"
    parts = [str(p) for p in loc]
    if len(loc) >= 2 and loc[0] == "conditions" and isinstance(loc[1], int):
        cond = conditions[loc[1]] if loc[1] < len(conditions) else None
        if isinstance(cond, dict) and "name" in cond:
            parts[1] = f"{loc[1]}({cond['name']})"
    return ".".join(parts)


def _read_raw(path: Path, seen: tuple[Path, ...] = ()) -> dict:
    """The file's mapping; with `extends: OTHER.yaml` (relative to the file) it is deep-merged
    over OTHER's, OTHER's data files named from the variant's folder (a variant names only
    what differs; lists are replaced, a variant that
    names `conditions` or `grids` replaces the base's whole set of both, one that names
    `condition_changes` changes the named conditions only, `drop_conditions` drops the
    named ones and `keep_conditions` drops all others; a variant that replaces the conditions
    drops the base's three selectors with them). The base's `report.figures` stay the base's:
    they are drawn from its own rows.
    """
    try:
        raw = yaml.load(path.read_text(encoding="utf-8"), Loader=_Loader)
    except FileNotFoundError:
        raise ConfigError([f"{path}: file not found"]) from None
    except IsADirectoryError:
        raise ConfigError([f"{path}: a directory; expected an experiment YAML file"]) from None
    except UnicodeDecodeError as exc:
        raise ConfigError([f"{path}: not UTF-8 text ({exc.reason} at byte {exc.start}); "
                           "expected an experiment YAML file"]) from None
    except OSError as exc:
        raise ConfigError([f"{path}: cannot be read ({exc.strerror})"]) from None
    except yaml.YAMLError as exc:
        raise ConfigError([f"{path}: not valid YAML: {exc}"]) from None
    if not isinstance(raw, dict):
        raise ConfigError([f"{path}: expected a mapping at the top level"])
    raw = dict(raw)
    raw.pop("anchors", None)  # holds YAML anchors only
    parent = raw.pop("extends", None)
    if parent is None:
        return raw
    base_path = (path.parent / str(parent)).resolve()
    if base_path in seen:
        raise ConfigError([f"{path}: extends: {parent} makes a cycle"])
    base = _rebase_data_files(_read_raw(base_path, seen + (path.resolve(),)),
                              base_path.parent, path.resolve().parent)
    if "name" not in raw:
        raise ConfigError([f"{path}: name: required in a variant (extends: {parent}); without "
                           f"a name of its own its results would go to its base's folder, "
                           f"results/{base.get('name', '<base>')}/, among the base's rows"])
    if isinstance(base.get("report"), dict):
        base["report"].pop("figures", None)
    inherited = None
    if "conditions" in raw or "grids" in raw:
        for key in ("conditions", "grids", *SELECTORS):  # the base's selectors name the
            base.pop(key, None)                         # base's conditions, gone here
        inherited = copy.deepcopy(base.get("report"))
    merged = _deep_merge(base, raw)
    if isinstance(inherited, dict):
        merged[INHERITED_REPORT] = inherited
    return merged


SELECTORS = ("condition_changes", "drop_conditions", "keep_conditions")


def _rebase_data_files(node: Any, named_in: Path, read_from: Path) -> Any:
    """`node` with every relative `file:` it holds (a data file, named in the file in folder
    `named_in`) rewritten relative to `read_from`, the variant's folder, so it names the
    same file from there."""
    if isinstance(node, dict):
        return {k: (os.path.relpath(named_in / v, read_from)
                    if k == "file" and isinstance(v, str) and not Path(v).is_absolute()
                    else _rebase_data_files(v, named_in, read_from)) for k, v in node.items()}
    if isinstance(node, list):
        return [_rebase_data_files(v, named_in, read_from) for v in node]
    return node


def _apply_condition_changes(conditions: list, changes: Any, where: str,
                             errors: list[str]) -> list:
    """The conditions with `changes` (condition name -> partial condition mapping, as a variant
    names them) deep-merged into the named ones."""
    if changes is None:
        return conditions
    if not isinstance(changes, dict):
        errors.append(f"{where}: expected a mapping of condition names to partial conditions")
        return conditions
    names = [c.get("name") if isinstance(c, dict) else None for c in conditions]
    out = list(conditions)
    for name, patch in changes.items():
        if name not in names:
            errors.append(f"{where}.{name}: no condition named {name!r}; conditions: "
                          f"{', '.join(str(n) for n in names if n is not None)}")
        elif not isinstance(patch, dict) or "name" in patch:
            errors.append(f"{where}.{name}: expected a partial condition mapping without "
                          f"'name' (got {repr(patch)[:80]})")
        else:
            i = names.index(name)
            out[i] = _deep_merge(out[i], patch)
    return out


INHERITED_REPORT = "__inherited_report__"  # the base's report, where a variant replaced its
                                           # conditions (loader bookkeeping, never a key)


def _prune_inherited_report(raw: dict, names: set[str]) -> None:
    """Drop from the report what the base declared about conditions the variant no longer
    has (its conditions replaced): pairs, compared pairs, paper figures, setups and a
    baseline naming them.
    What the variant itself declares stays, and is checked as usual."""
    inherited, report = raw.pop(INHERITED_REPORT, None), raw.get("report")
    if not isinstance(inherited, dict) or not isinstance(report, dict):
        return
    for key in ("pairs", "compare"):
        if isinstance(report.get(key), list):
            report[key] = [p for p in report[key] if not (
                p in (inherited.get(key) or []) and isinstance(p, list) and set(p) - names)]
    if isinstance(report.get("paper"), dict):
        report["paper"] = {k: v for k, v in report["paper"].items()
                           if k in names or (inherited.get("paper") or {}).get(k) != v}
    if report.get("baseline") not in names and \
            report.get("baseline") == inherited.get("baseline"):
        report.pop("baseline", None)
    setups = report.get("setups")
    if isinstance(setups, dict) and setups == inherited.get("setups") and \
            {c for row in (setups.get("rows") or {}).values() for c in row} - names:
        report.pop("setups")


def _drop_conditions(conditions: list, raw: dict, names: Any, where: str,
                     errors: list[str]) -> list:
    """The conditions less the `names` a variant drops, and the report's pairs, compared pairs
    and paper figures that name them."""
    if names is None:
        return conditions
    known = [c.get("name") if isinstance(c, dict) else None for c in conditions]
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        errors.append(f"{where}: expected a list of condition names")
        return conditions
    for n in names:
        if n not in known:
            errors.append(f"{where}: no condition named {n!r}; conditions: "
                          f"{', '.join(str(k) for k in known if k is not None)}")
    report = raw.get("report")
    if isinstance(report, dict):
        for key in ("pairs", "compare"):
            if isinstance(report.get(key), list):
                report[key] = [p for p in report[key]
                               if not (isinstance(p, list) and set(p) & set(names))]
        if isinstance(report.get("paper"), dict):
            report["paper"] = {k: v for k, v in report["paper"].items() if k not in names}
    return [c for c, n in zip(conditions, known) if n not in names]


def load_experiment(path: str | Path, task_override: dict | None = None) -> Experiment:
    """Read, expand and validate one experiment YAML; raise ConfigError listing every error.
    `task_override` is deep-merged into the task (before the conditions' own changes), as the
    command line's `--rig` does."""
    path = Path(path)
    raw = _read_raw(path)
    errors: list[str] = []
    task = raw.pop("task", None)
    if task is None:
        errors.append(f"{path}: task: required key missing")
    elif task_override:
        task = _deep_merge(task, task_override)
    conditions = list(raw.pop("conditions", None) or [])
    for gi, grid in enumerate(raw.pop("grids", None) or []):
        conditions += _expand_grid(grid, f"{path}: grids.{gi}", errors)
    conditions = _apply_condition_changes(conditions, raw.pop("condition_changes", None),
                                          f"{path}: condition_changes", errors)
    conditions = _drop_conditions(conditions, raw, raw.pop("drop_conditions", None),
                                  f"{path}: drop_conditions", errors)
    keep = raw.pop("keep_conditions", None)
    if keep is not None:
        known = [c.get("name") for c in conditions if isinstance(c, dict)]
        dropped = [n for n in known if n not in keep] if isinstance(keep, list) else keep
        if isinstance(keep, list):
            errors += [f"{path}: keep_conditions: no condition named {n!r}; conditions: "
                       f"{', '.join(str(k) for k in known)}" for n in keep if n not in known]
        conditions = _drop_conditions(conditions, raw, dropped, f"{path}: keep_conditions",
                                      errors)
    _prune_inherited_report(raw, {c.get("name") for c in conditions if isinstance(c, dict)})
    resolved = []
    for cond in conditions:
        if not isinstance(cond, dict):
            resolved.append(cond)
            continue
        cond = dict(cond)
        override = cond.pop("task", {}) or {}
        cond["task"] = _deep_merge(task or {}, override) if isinstance(override, dict) else override
        resolved.append(cond)
    raw["conditions"] = resolved
    try:
        exp = Experiment.model_validate(raw, context={BASE_DIR: path.resolve().parent})
    except ValidationError as exc:
        for e in exc.errors():
            loc = _format_loc(e["loc"], resolved)
            msg = e["msg"]
            if e["type"] == "extra_forbidden":
                msg = f"unknown key {e['loc'][-1]!r} (misspelt?)"
            elif e["type"] not in ("missing",) and not isinstance(e.get("input"), dict):
                msg = f"{msg} (got {repr(e.get('input'))[:80]})"
            errors.append(f"{path}: {loc}: {msg}")
        exp = None
    if exp is not None:
        errors += _native_option_errors(exp, path, resolved)
    if errors:
        raise ConfigError(errors)
    return exp


def _native_option_errors(exp: Experiment, path: Path, raw_conditions: list) -> list[str]:
    """Each available solver's refusal of the native options a condition gives it."""
    errors = []
    for i, c in enumerate(exp.conditions):
        for key, cfg in c.solver_configs().items():
            backend = get_backend(cfg.name)
            if not cfg.options or backend.availability() is not None:
                continue
            why = refusal(backend, cfg)
            if why:
                loc = _format_loc(("conditions", i, key, "options"), raw_conditions)
                errors.append(f"{path}: {loc}: {cfg.name} refuses these options: {why}")
    return errors
