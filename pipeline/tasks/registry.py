"""Task kinds: what a trial does, registered by the module that implements it.

A kind declares its config schema (`kind: Literal[name]`, validated as the condition's
`task:`), the formulation kinds it accepts, `sample(task, rng) -> dict` (the trial's draw,
from `(experiment seed, trial index)` only), `run(condition, sample, time_limit_s) ->
TrialOutcome`, `record(path, recording_id, trajectories, verdict)` (its Rerun recording, with
the trial's pipeline.recording.Verdict; or None),
the task metrics its rows carry (what `report.metrics` may name), whether its trials are
episodes (a condition may name an `initial_solver`), `check(condition)` for what the
condition's parts must agree on (raise ValueError naming the keys), and `prepare(condition)`,
run once per condition before its trials, in the runner's process: what every trial would
otherwise repeat and count in its time (compiling the problem's derivatives). A kind whose trials
drive a rig (`one_at_a_time`) never runs two trials at once, whatever `--workers` says;
`cacheable(condition)` False means its rows are always recomputed (a real rig's).
`compute_bound`: its trials use a CPU throughout, so a failed one that had less than half its
wall time on a CPU was starved by the machine and is retried (pipeline.sandbox).
`friction_homotopy`: whether its trials solve through `formulation.friction.homotopy` (the
other kinds solve once at eps, and a condition naming one is refused). `run_flags`: the
command-line flags of `python -m pipeline run` that apply to its experiments (RunFlag), and
`layouts`: (name, `draw(rows, experiment, heading) -> markdown lines`), the report layouts an
experiment of this kind may name in `report.layout`. `commands`: `python -m pipeline NAME
ARGS...` entry points of its own, (NAME,
"module:function") with `function(argv) -> exit code`, imported when called (they may read
experiments, which this registry's discovery must not need).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

from common.plugins import Registry, always_available


@dataclass(frozen=True)
class RunFlag:
    """A flag of `python -m pipeline run` that a task kind adds: `flag` with argparse's
    keywords `options`, and `task_override(value)`, the mapping deep-merged into every
    condition's task when it is given; `recompute`: its trials then run again rather than come
    from the cache."""

    flag: str
    options: dict
    task_override: Callable[[Any], dict]
    recompute: bool = False


@dataclass(frozen=True)
class TaskKind:
    name: str
    config: type
    formulations: frozenset[str]
    sample: Callable
    run: Callable
    metrics: tuple[str, ...]
    record: Callable | None = None
    episodes: bool = False
    check: Callable | None = None
    prepare: Callable | None = None
    one_at_a_time: bool = False
    cacheable: Callable | None = None
    friction_homotopy: bool = False
    compute_bound: bool = False
    availability: Callable[[], str | None] = always_available
    run_flags: tuple[RunFlag, ...] = ()
    layouts: tuple[tuple[str, Callable], ...] = ()
    commands: tuple[tuple[str, str], ...] = ()


TASKS: Registry[TaskKind] = Registry("task kind", ("pipeline.tasks",))
