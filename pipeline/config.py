"""Experiment definitions: YAML -> validated pydantic models, with grids expanded.

An experiment file has `name`, `seed`, `trials`, `time_limit_s`, a `task` (chosen by `kind`),
`conditions` (each names its formulation and solver explicitly) and optional `grids` that
expand into more conditions. A condition may override any task key with a partial `task`
mapping. Every error names the file, the key path and what was expected, all at once.
"""
from __future__ import annotations

import copy
import fnmatch
import itertools
import re
from pathlib import Path
from typing import Annotated, Any, Literal, Union

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from formulations.pusher_slider.mujoco_plant import MujocoPlantParams as _MJ
from pipeline.data_files import BASE_DIR, DataFile
from solvers.native_options import refusal
from solvers.registry import get_backend
from solvers.settings import SolverConfig


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


# ----------------------------------------------------------------------------- formulations
class CCFriction(Strict):
    """Complementarity friction (1), relaxed by slacks with L1 weight `slack_weight`."""

    kind: Literal["cc"]
    slack_weight: float = Field(1e3, ge=0)


class STCFriction(Strict):
    """STC friction (8) in one of the forms of formulations.stc.

    `homotopy`: smoothing widths solved first, in order, each solve starting from the previous
    solution, before the final solve at `eps` (smooth and squared forms only).
    """

    kind: Literal["stc"]
    form: Literal["literal", "smooth", "squared", "aux"]
    eps: float = Field(1e-2, gt=0)
    slack_weight: float = Field(0.0, ge=0)
    homotopy: list[float] = []

    @model_validator(mode="after")
    def _homotopy_decreasing(self):
        if not self.homotopy:
            return self
        if self.form not in ("smooth", "squared"):
            raise ValueError(f"homotopy needs a smoothed form (smooth, squared), not {self.form!r}")
        widths = [*self.homotopy, self.eps]
        if any(b >= a for a, b in zip(widths, widths[1:])):
            raise ValueError(f"homotopy widths must decrease to eps: got {widths}")
        return self


class QsNlpFormulation(Strict):
    """The direct NLP (9) for quasi-static pushing."""

    kind: Literal["qs_nlp"]
    friction: Annotated[Union[CCFriction, STCFriction], Field(discriminator="kind")]
    integrator: Literal["euler", "rk4"] = Field(
        "euler", description="dynamics over a step: explicit Euler as (9b), or RK4 with the "
                             "input held")

    @property
    def problem_kind(self) -> str:
        return "nlp"


class QsMiqpFormulation(Strict):
    """The hybrid MIQP of Hogan & Rodriguez, linearised about a nominal trajectory."""

    kind: Literal["qs_miqp"]
    sections: list[int] = [1, 5, 5, 5, 5, 5, 5, 4]
    mode_weights: list[float] = [0.0, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1]
    big_m_force: float = Field(0.6, gt=0)
    big_m_velocity: float = Field(0.2, gt=0)
    condensed: bool = False

    @property
    def problem_kind(self) -> str:
        return "miqp"

    @model_validator(mode="after")
    def _sections_match(self):
        if len(self.mode_weights) != len(self.sections):
            raise ValueError(f"mode_weights has {len(self.mode_weights)} entries but sections has "
                             f"{len(self.sections)}; give one weight per section")
        return self


class ProbeFormulation(Strict):
    """No optimisation: the executor probe task's behaviour (for testing the pipeline)."""

    kind: Literal["probe"]
    behaviour: Literal["ok", "raise", "crash", "hang"] = "ok"
    sleep_s: float = Field(0.0, ge=0)

    @property
    def problem_kind(self) -> str:
        return "none"


Formulation = Annotated[Union[QsNlpFormulation, QsMiqpFormulation, ProbeFormulation],
                        Field(discriminator="kind")]


# ----------------------------------------------------------------------------- tasks
class SliderConfig(Strict):
    side: float = Field(0.09, gt=0, description="m")
    mass: float = Field(1.05, gt=0, description="kg")
    mu_ground: float = Field(0.35, gt=0)
    mu_pusher: float = Field(0.3, gt=0)


class LimitsConfig(Strict):
    fn_max: float = Field(1.0, gt=0, description="N")
    dpy_max: float = Field(0.1, gt=0, description="m/s")
    py_max: float = Field(0.045, gt=0, description="m")


class WeightsConfig(Strict):
    q: tuple[float, float, float, float]
    q_n: tuple[float, float, float, float]
    r: tuple[float, float, float]


class HorizonConfig(Strict):
    n: int = Field(35, gt=0)
    h: float = Field(0.1, gt=0, description="s")


class Range(Strict):
    low: float
    high: float

    @model_validator(mode="after")
    def _ordered(self):
        if self.low > self.high:
            raise ValueError(f"low ({self.low}) must not exceed high ({self.high})")
        return self


class GoalRanges(Strict):
    """Uniform goal ranges relative to the start pose: x, y in m, theta in rad."""

    x: Range
    y: Range
    theta: Range


class PlanningSuccess(Strict):
    position_tol_m: float = Field(gt=0)
    orientation_tol_rad: float = Field(gt=0)
    friction_tol: float = Field(gt=0, description="N, largest friction-law violation allowed")
    slip_threshold: float = Field(1e-3, gt=0, description="m/s, |dpy| above this is sliding")


def check_contact_limit(task) -> None:
    """The contact-point limit lies on the pushed face: py_max <= side / 2."""
    if task.limits.py_max > 0.5 * task.slider.side:
        raise ValueError(f"limits.py_max ({task.limits.py_max} m) exceeds half of slider.side "
                         f"({task.slider.side} m): the contact point must lie on the face")


class QsPlanningTask(Strict):
    """Plan a push from rest to a random goal with a static initial guess; judge the plan by
    rolling it out on the exact plant."""

    kind: Literal["qs_planning"]
    slider: SliderConfig = SliderConfig()
    limits: LimitsConfig = LimitsConfig()
    weights: WeightsConfig
    horizon: HorizonConfig = HorizonConfig()
    goal: GoalRanges
    success: PlanningSuccess
    plant_substep_s: float = Field(0.005, gt=0)
    record: bool = True

    @model_validator(mode="after")
    def _consistent(self):
        check_contact_limit(self)
        return self


class LineReference(Strict):
    """Straight line along world +x from the origin, heading 0 (m, m/s)."""

    kind: Literal["line"]
    length_m: float = Field(gt=0)
    speed_mps: float = Field(gt=0)


class EightReference(Strict):
    """Two tangent circles of `radius_m` forming an eight, `laps` times at a uniform angular
    velocity (rad/s); the heading follows the path."""

    kind: Literal["eight"]
    radius_m: float = Field(gt=0)
    laps: int = Field(gt=0)
    angular_velocity_radps: float = Field(gt=0)


class EpisodeSuccess(Strict):
    """Episode success: final position error (m), the slider never farther than `workspace_m`
    from the reference, the pusher off the face at most `max_off_face_s` in all."""

    final_error_m: float = Field(gt=0)
    workspace_m: float = Field(gt=0)
    max_off_face_s: float = Field(ge=0)
    slip_threshold: float = Field(1e-3, gt=0, description="m/s, |dpy| above this is sliding")


class PathReference(Strict):
    """Waypoints from a CSV file (header x_m,y_m; world frame, m), followed at `speed_mps`
    with the heading along the path; `file` is relative to the experiment file's folder."""

    kind: Literal["path"]
    file: DataFile
    speed_mps: float = Field(gt=0)


class MotionConePlantConfig(Strict):
    """The exact quasi-static motion-cone plant, integrated with RK4 substeps."""

    kind: Literal["motion_cone"]
    substep_s: float = Field(0.005, gt=0)
    limit_surface_c_m: float | None = Field(
        None, gt=0, description="the plant's limit-surface ratio c (m), for a plant that "
        "differs from the controller's model; default: the model's (uniform pressure)")


class MujocoPlantConfig(Strict):
    """MuJoCo box on a grid of support spheres, pushed by a velocity-driven round pusher; the
    fields, units and defaults are those of formulations.pusher_slider.mujoco_plant's
    MujocoPlantParams. Its mode is read from the pusher's slip along the face with
    `slip_threshold_mps`."""

    kind: Literal["mujoco"]
    timestep_s: float = Field(_MJ.timestep_s, gt=0)
    support_grid: int = Field(_MJ.support_grid, ge=2)
    support_radius_m: float = Field(_MJ.support_radius_m, gt=0)
    slider_height_m: float = Field(_MJ.slider_height_m, gt=0)
    pusher_radius_m: float = Field(_MJ.pusher_radius_m, gt=0)
    pusher_gain: float = Field(_MJ.pusher_gain, gt=0)
    pusher_mass_kg: float = Field(_MJ.pusher_mass_kg, gt=0)
    solref: tuple[float, float] = _MJ.solref
    solimp: tuple[float, float, float] = _MJ.solimp
    cone: Literal["elliptic", "pyramidal"] = _MJ.cone
    slip_threshold_mps: float = Field(_MJ.slip_threshold_mps, gt=0)


PlantConfig = Annotated[Union[MotionConePlantConfig, MujocoPlantConfig],
                        Field(discriminator="kind")]


class QsMpcTask(Strict):
    """Closed-loop tracking: a controller re-solved every control period drives a plant (the
    exact motion-cone plant or MuJoCo) along a reference from a perturbed start; its first input
    is applied as a world-frame pusher velocity held over the period."""

    kind: Literal["qs_mpc"]
    slider: SliderConfig = SliderConfig()
    limits: LimitsConfig = LimitsConfig()
    weights: WeightsConfig
    horizon: HorizonConfig = HorizonConfig()
    control_period_s: float | None = Field(None, gt=0, description="s; default: horizon.h")
    reference: Annotated[Union[LineReference, EightReference, PathReference],
                         Field(discriminator="kind")]
    perturbation: tuple[float, float, float, float] = Field(
        description="start drawn uniformly within +-[x m, y m, theta rad, py m] of the reference")
    initial_control: Literal["feasible", "trivial"] = Field(
        description="first initial guess / MIQP nominal inputs: the reference's own sticking "
                    "inputs, or zeros")
    success: EpisodeSuccess
    plant: PlantConfig = MotionConePlantConfig(kind="motion_cone")
    record: bool = True

    @property
    def period(self) -> float:
        return self.control_period_s or self.horizon.h

    @model_validator(mode="after")
    def _consistent(self):
        check_contact_limit(self)
        if self.perturbation[3] > self.limits.py_max:
            raise ValueError(f"perturbation[3] ({self.perturbation[3]} m, the contact point's) "
                             f"exceeds limits.py_max ({self.limits.py_max} m)")
        if self.period > self.horizon.n * self.horizon.h:
            raise ValueError(f"control_period_s ({self.period} s) is longer than the horizon "
                             f"horizon.n * horizon.h ({self.horizon.n * self.horizon.h:g} s)")
        if self.success.final_error_m > self.success.workspace_m:
            raise ValueError(f"success.final_error_m ({self.success.final_error_m} m) exceeds "
                             f"success.workspace_m ({self.success.workspace_m} m)")
        if self.plant.kind == "mujoco" and self.plant.support_radius_m >= 0.5 * self.slider.side:
            raise ValueError(f"plant.support_radius_m ({self.plant.support_radius_m} m) does not "
                             f"fit under the box: it must be below half of slider.side "
                             f"({self.slider.side} m)")
        return self


class ProbeTask(Strict):
    """Exercises the executor (raise, crash, hang) without solving anything."""

    kind: Literal["probe"]
    record: bool = False


Task = Annotated[Union[QsPlanningTask, QsMpcTask, ProbeTask], Field(discriminator="kind")]

TASK_FORMULATIONS = {"qs_planning": {"qs_nlp"}, "qs_mpc": {"qs_nlp", "qs_miqp"},
                     "probe": {"probe"}}


# ----------------------------------------------------------------------------- experiment
class Condition(Strict):
    """One formulation + solver on one task. `initial_solver` (qs_mpc only) solves an
    episode's first problem, the one with no previous solution to shift, before the first
    command: a scheme that iterates only a little per step (real-time iterations) starts
    from that solution; its time is stored apart from the control steps' times."""

    name: str = Field(pattern=r"^[A-Za-z0-9_.+-]+$")
    formulation: Formulation
    solver: SolverConfig | None = None
    initial_solver: SolverConfig | None = None
    task: Task

    def solver_configs(self) -> dict[str, SolverConfig]:
        """The solver configs the condition names, by key ('solver', 'initial_solver')."""
        return {k: v for k, v in (("solver", self.solver), ("initial_solver", self.initial_solver))
                if v is not None}

    @model_validator(mode="after")
    def _compatible(self):
        allowed = TASK_FORMULATIONS[self.task.kind]
        if self.formulation.kind not in allowed:
            raise ValueError(f"task kind {self.task.kind!r} takes formulation kinds "
                             f"{sorted(allowed)}, not {self.formulation.kind!r}")
        kind = self.formulation.problem_kind
        if kind == "none":
            return self
        if self.solver is None:
            raise ValueError(f"formulation {self.formulation.kind!r} needs a solver")
        for key, solver in self.solver_configs().items():
            solver_kind = get_backend(solver.name).problem_kind
            if solver_kind != kind:
                raise ValueError(f"{key} {solver.name!r} solves {solver_kind} problems but "
                                 f"formulation {self.formulation.kind!r} is a {kind}")
        if self.formulation.kind == "qs_miqp" and \
                sum(self.formulation.sections) != self.task.horizon.n:
            raise ValueError(f"formulation.sections {self.formulation.sections} cover "
                             f"{sum(self.formulation.sections)} steps but task.horizon.n is "
                             f"{self.task.horizon.n}")
        if self.initial_solver is not None and self.task.kind != "qs_mpc":
            raise ValueError(f"initial_solver applies to qs_mpc tasks (episodes), not to "
                             f"{self.task.kind!r}")
        return self


class ReportConfig(Strict):
    """Report settings: shift of the shifted geometric mean (s), baseline condition of the
    paired tests, task metrics shown as mean, min and max over all trials, the paper's figures."""

    time_shift_s: float = Field(0.01, gt=0, description="shift of the shifted geometric mean, s")
    metrics: list[str] = []
    baseline: str | None = None
    paper: dict[str, dict[str, float]] = {}
    paper_note: str = ""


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
        unknown = sorted(set(self.report.paper) - set(names))
        if unknown:
            raise ValueError(f"report.paper names {', '.join(map(repr, unknown))}, not among "
                             f"the conditions: {', '.join(names)}")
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
    over OTHER's (a variant names only what differs; lists are replaced, a variant that
    names `conditions` or `grids` replaces the base's whole set of both, and one that names
    `condition_changes` changes the named conditions only)."""
    try:
        raw = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise ConfigError([f"{path}: file not found"]) from None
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
    base = _read_raw(base_path, seen + (path.resolve(),))
    if "conditions" in raw or "grids" in raw:
        base.pop("conditions", None)
        base.pop("grids", None)
    return _deep_merge(base, raw)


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


def load_experiment(path: str | Path) -> Experiment:
    """Read, expand and validate one experiment YAML; raise ConfigError listing every error."""
    path = Path(path)
    raw = _read_raw(path)
    errors: list[str] = []
    task = raw.pop("task", None)
    if task is None:
        errors.append(f"{path}: task: required key missing")
    conditions = list(raw.pop("conditions", None) or [])
    for gi, grid in enumerate(raw.pop("grids", None) or []):
        conditions += _expand_grid(grid, f"{path}: grids.{gi}", errors)
    conditions = _apply_condition_changes(conditions, raw.pop("condition_changes", None),
                                          f"{path}: condition_changes", errors)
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
