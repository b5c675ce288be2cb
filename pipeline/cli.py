"""Command line: python -m pipeline check|run|report|diff FILE [options], or
python -m pipeline list (every registered task kind, formulation, solver and plant), or a
task kind's own command (`python -m pipeline list` names them; the hardware kind's are
dry-run and replay). A task kind adds its flags to `run` (the hardware kind: --rig, --live)."""
from __future__ import annotations

import argparse
import importlib
import re
import socket
import sys
import tempfile
import time
from pathlib import Path

from pipeline.config import ConfigError, Experiment, load_experiment
from pipeline.executor import default_workers
from pipeline.provenance import ROOT
from pipeline.store import UnreadableResults
from pipeline.tasks.registry import TASKS, RunFlag

RESULTS = ROOT / "results"
REFERENCE = RESULTS / "reference"


class UsageError(Exception):
    """A command-line value that cannot be used: reported in one line, exit 2, nothing written."""


def out_dir_of(exp: Experiment, out: str | None) -> Path:
    path = Path(out) / exp.name if out else RESULTS / exp.name
    if REFERENCE in path.resolve().parents or path.resolve() == REFERENCE:
        raise UsageError(f"argument --out: {path} is inside {REFERENCE}, which holds read-only "
                         "reference results (make reference EXP=... regenerates them); choose "
                         "another --out")
    return path


def writable(path: Path) -> None:
    """`path` (a results folder) exists or can be made, and takes a file."""
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path, prefix=".write-test-"):
            pass
    except OSError as exc:
        raise UsageError(f"argument --out: the results folder {path} cannot be written "
                         f"({exc.strerror or exc}); choose another --out") from None


ADDRESS = re.compile(r"^(tcp|tls)://(\[[0-9a-fA-F:]+\]|[^:/\s]+):(\d{1,5})$")


def reachable(address: str) -> None:
    """`address` is a Dask scheduler's URL and something listens there (checked before a run
    writes anything)."""
    m = ADDRESS.match(address)
    if m is None:
        raise UsageError(f"argument --address: expected tcp://HOST:PORT or tls://HOST:PORT of a "
                         f"Dask scheduler, got {address!r}")
    host, port = m.group(2).strip("[]"), int(m.group(3))
    try:
        socket.create_connection((host, port), timeout=5.0).close()
    except OSError as exc:
        raise UsageError(f"argument --address: no Dask scheduler answers at {address} "
                         f"({exc.strerror or exc}); start one (dask scheduler) or drop "
                         f"--address") from None


def positive_int(text: str) -> int:
    return _int_at_least(text, 1)


def index(text: str) -> int:
    return _int_at_least(text, 0)


def _int_at_least(text: str, low: int) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= {low}, got {text!r}") from None
    if value < low:
        raise argparse.ArgumentTypeError(f"expected an integer >= {low}, got {value}")
    return value


def positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number > 0, got {text!r}") from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"expected a number > 0, got {text}")
    return value


def check_selection(exp: Experiment, args) -> None:
    """The values that need the experiment: a pattern that matches no condition."""
    if args.only is not None and not exp.select(args.only):
        raise UsageError(f"argument --only: {args.only!r} matches no condition of {exp.name}; "
                         f"conditions: {', '.join(c.name for c in exp.conditions)}")


def cmd_check(exp: Experiment, args) -> int:
    from pipeline.runner import trial_indices, unavailable_conditions
    from pipeline.trial import flatten
    conds = exp.select(args.only)
    indices = trial_indices(exp, args.trials, args.trial)
    n = len(indices)
    total = sum(sum(i < c.trial_count(exp.trials) for i in indices) for c in conds)
    unavailable = unavailable_conditions(conds)
    print(f"{exp.name}: {len(conds)} conditions x {n} trials = {total} trials "
          f"(seed {exp.seed}, time limit {exp.time_limit_s} s)")
    flats = [flatten(c.model_dump(include={"formulation", "task"})) for c in conds]
    varying = _varying_keys(flats)
    for c, flat in zip(conds, flats):
        solver = _solver_summary(c.solver) if c.solver else "-"
        if c.initial_solver:
            solver += f", first solve {_solver_summary(c.initial_solver)}"
        note = f"   UNAVAILABLE: {unavailable[c.name]}" if c.name in unavailable else ""
        if c.trial_count(exp.trials) < exp.trials:
            note += f"   trials 0..{c.trial_count(exp.trials) - 1} only (max_trials)"
        desc = c.formulation_kind.label(c.formulation)
        rest = ", ".join(f"{k}={flat[k]}" for k in varying
                         if k in flat and not (k.startswith("formulation.")
                                               and k.endswith(".kind")))
        print(f"  {c.name:<26} solver={solver:<24} {desc}{'  ' + rest if rest else ''}{note}")
    return 0


def _solver_summary(cfg) -> str:
    """The solver's name, how it stops (its tolerance, or a fixed number of real-time
    iterations), a Hessian other than the exact one and a scaled objective."""
    notes = (", Gauss-Newton" if cfg.hessian == "gauss_newton" else "") + \
        (", objective scaled" if cfg.objective_scaling != "none" else "")
    if cfg.real_time_iteration:
        return f"{cfg.name} ({cfg.max_iter} real-time iterations{notes})"
    return f"{cfg.name} (tol {cfg.tol:g}{notes})"


def _varying_keys(flats: list[dict]) -> list[str]:
    """Dotted keys whose values differ between the flattened conditions that have them."""
    keys = sorted(set().union(*flats)) if flats else []
    return [k for k in keys if len({repr(f[k]) for f in flats if k in f}) > 1]


def cmd_run(exp: Experiment, args) -> int:
    from pipeline.report import write_report
    from pipeline.runner import Interrupted, UnavailableSolvers, run_experiment
    t0 = time.monotonic()
    try:
        summary = run_experiment(exp, out_dir_of(exp, args.out), only=args.only,
                                 trials=args.trials, trial=args.trial, workers=args.workers,
                                 executor=args.executor, address=args.address, force=args.force,
                                 skip_unavailable=args.skip_unavailable)
    except UnavailableSolvers as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except Interrupted as exc:
        print(f"\ninterrupted: {exc.summary.computed} trials of this run stored (those cut "
              f"short marked interrupted); the same command resumes where it stopped",
              file=sys.stderr)
        return 130
    md, text = write_report(exp, summary.out_dir)
    print(text)
    for path in summary.damaged:
        print(f"damaged row file moved aside and its trial recomputed: {path}")
    for path in summary.unfinished_logs:
        print(f"the MCAP log of a trial killed earlier, kept: {path}")
    print(f"{summary.computed} computed, {summary.cached} cached; {summary.failed} of the "
          f"{summary.computed} computed failed (the table counts every trial's); "
          f"{len(summary.damaged)} damaged rows recomputed; "
          f"skipped conditions: {len(summary.skipped)}; table: {md}; "
          f"{time.monotonic() - t0:.1f} s")
    return 0


def cmd_report(exp: Experiment, args) -> int:
    from pipeline.report import write_report
    md, text = write_report(exp, out_dir_of(exp, args.out))
    print(text)
    print(f"written: {md} (+ .csv, .tex)")
    return 0


def cmd_diff(exp: Experiment, args) -> int:
    """Exit 0 when every selected reference trial agrees with the fresh run, 1 otherwise."""
    from pipeline.diff import diff_dirs, format_diff
    fresh = out_dir_of(exp, args.out)
    ref = (Path(args.reference) if args.reference else REFERENCE) / exp.name
    result = diff_dirs(exp.name, fresh, ref, trials=args.trials, only=args.only, rtol=args.rtol)
    print(format_diff(result, fresh, ref))
    return 0 if result.ok else 1


def task_kind_flags() -> dict[str, tuple[RunFlag, list[str]]]:
    """Every task kind's `run` flags: flag -> (its spec, the kinds that declare it)."""
    flags: dict[str, tuple[RunFlag, list[str]]] = {}
    for kind in TASKS.all().values():
        for spec in kind.run_flags:
            flags.setdefault(spec.flag, (spec, []))[1].append(kind.name)
    return flags


def task_kind_commands() -> dict[str, str]:
    """Every task kind's own commands: name -> "module:function"."""
    return {name: target for kind in TASKS.all().values() for name, target in kind.commands}


def run_command(target: str, argv: list[str]) -> int:
    module, function = target.split(":")
    return getattr(importlib.import_module(module), function)(argv)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    commands = task_kind_commands()
    if argv and argv[0] in commands:
        return run_command(commands[argv[0]], argv[1:])
    ap = OneLineParser(prog="python -m pipeline", description=__doc__)
    ap.add_argument("command", choices=["check", "run", "report", "diff", "list"])
    ap.add_argument("file", nargs="?", help="experiment YAML (not for list)")
    ap.add_argument("--trials", type=positive_int,
                    help="run (diff: compare) trials 0..K-1 instead of the YAML's count")
    ap.add_argument("--trial", type=index, help="run only trial i")
    ap.add_argument("--only", help="shell-style pattern of condition names")
    ap.add_argument("--workers", type=positive_int, default=default_workers())
    ap.add_argument("--executor", choices=["local", "dask"], default="local")
    ap.add_argument("--address", help="tcp://HOST:PORT of an existing Dask scheduler")
    ap.add_argument("--out", help="results root (default: results/)")
    ap.add_argument("--force", action="store_true", help="recompute cached trials")
    ap.add_argument("--reference", help="diff: reference results root (default: "
                    "results/reference/)")
    ap.add_argument("--rtol", type=positive_float, default=1e-6,
                    help="diff: relative tolerance of floating-point columns (default 1e-6)")
    flags = task_kind_flags()
    for flag, (spec, kinds) in flags.items():
        note = "; the trials run again rather than come from the cache" if spec.recompute else ""
        ap.add_argument(flag, **{**spec.options, "help": f"{', '.join(kinds)} experiments: "
                                 f"{spec.options.get('help', '')}{note}"})
    ap.add_argument("--skip-unavailable", action="store_true",
                    help="run conditions whose solvers are available, report the rest skipped")
    try:
        args = ap.parse_args(argv)
    except UsageError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if args.command == "list":
        from pipeline.catalogue import catalogue
        print(catalogue())
        return 0
    if args.file is None:
        print(f"error: {args.command} needs an experiment YAML file", file=sys.stderr)
        return 2
    if args.address and args.executor != "dask":
        args.executor = "dask"
    if args.trials is not None and args.trial is not None:
        print("error: arguments --trials and --trial: give one of them", file=sys.stderr)
        return 2
    try:
        exp = load_experiment(args.file)
        override: dict = {}
        for flag, (spec, declared) in flags.items():
            given = getattr(args, flag.lstrip("-").replace("-", "_"))
            if given is None:
                continue
            others = {c.task.kind for c in exp.conditions} - set(declared)
            if others:
                print(f"error: {flag} applies to experiments of task kind "
                      f"{', '.join(declared)}, not {', '.join(sorted(others))}", file=sys.stderr)
                return 2
            override.update(spec.task_override(given))
            args.force = args.force or spec.recompute
        if override:
            exp = load_experiment(args.file, override)
    except ConfigError as exc:
        print(f"{args.file}: {len(exc.errors)} error(s):", file=sys.stderr)
        for e in exc.errors:
            print(f"  {e}", file=sys.stderr)
        return 2
    try:
        check_selection(exp, args)
        if args.trial is not None and args.trial >= exp.trials:
            raise UsageError(f"argument --trial: {args.trial} is beyond {exp.name}'s trials "
                             f"0..{exp.trials - 1}; --trials K runs trials 0..K-1 past the "
                             f"YAML's count")
        if args.command != "check":
            out_dir_of(exp, args.out)
        if args.command == "run":
            if args.address:
                reachable(args.address)
            writable(out_dir_of(exp, args.out))
        return {"check": cmd_check, "run": cmd_run, "report": cmd_report, "diff": cmd_diff}[
            args.command](exp, args)
    except (UsageError, UnreadableResults) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


class OneLineParser(argparse.ArgumentParser):
    """An argument parser whose errors are one line naming the flag (no usage block)."""

    def error(self, message: str):
        raise UsageError(f"{message} (python -m pipeline --help lists the flags)")
