"""Task kinds, formulations, solvers and plants are plug-ins: a new task kind is one new
module, found, run and hashed into the cache key with no edit to any central file."""
import re
import subprocess
import sys
import textwrap

import pytest

from conftest import ROOT

PY = sys.executable

TOY_TASK = textwrap.dedent('''\
    """Toy task kind: rolls a die with a formulation that says how many faces it has."""
    from typing import Literal

    from formulations.registry import FORMULATIONS, FormulationKind
    from common.schema import Strict
    from pipeline.tasks.outcome import TrialOutcome
    from pipeline.tasks.registry import TASKS, TaskKind


    class DieTask(Strict):
        kind: Literal["die"]
        record: bool = False


    class Faces(Strict):
        kind: Literal["faces"]
        faces: int = 6


    def sample(task, rng):
        return {"u": float(rng.uniform())}


    def run(condition, sample, time_limit_s):
        roll = 1 + int(sample["u"] * condition.formulation.faces)
        return TrialOutcome(metrics={"success": roll > 1, "failure_reason": "", "status": "ok",
                                     "solver_time_s": 0.0, "iterations": 0, "objective": 0.0,
                                     "constraint_violation": 0.0, "roll": roll})


    FORMULATIONS.register(FormulationKind(name="faces", config=Faces, problem_kind="none"))
    TASKS.register(TaskKind(name="die", config=DieTask, formulations=frozenset({"faces"}),
                            sample=sample, run=run, metrics=("roll",)))
    ''')

TOY_EXPERIMENT = textwrap.dedent('''\
    name: die
    seed: 3
    trials: 4
    time_limit_s: 10
    task: {kind: die}
    conditions:
      - {name: d6, formulation: {kind: faces}}
      - {name: d20, formulation: {kind: faces, faces: 20}}
    report: {metrics: [roll]}
    ''')


def pipeline(tree, *args) -> subprocess.CompletedProcess:
    return subprocess.run([PY, "-m", "pipeline", *args], cwd=tree, capture_output=True,
                          text=True)


@pytest.mark.slow  # real time or a long run: make test-slow
def test_a_toy_task_kind_is_one_new_module(tree):
    (tree / "pipeline" / "tasks" / "die.py").write_text(TOY_TASK)
    (tree / "die.yaml").write_text(TOY_EXPERIMENT)
    listed = pipeline(tree, "list")
    assert re.search(r"die\s+formulations: faces", listed.stdout), listed.stdout
    run = pipeline(tree, "run", "die.yaml", "--workers", "1")
    assert run.returncode == 0, run.stderr[-2000:]
    assert "8 computed, 0 cached" in run.stdout and "| d20 |" in run.stdout
    assert "8 computed" not in pipeline(tree, "run", "die.yaml").stdout  # cached
    module = tree / "pipeline" / "tasks" / "die.py"
    module.write_text(module.read_text().replace("1 + int(", "2 + int("))  # the module is hashed
    assert "8 computed, 0 cached" in pipeline(tree, "run", "die.yaml").stdout


TOY_MODULES = {
    "formulations/secret.py": '''\
        """Toy formulation: a secret number to guess, between 1 and `top`."""
        from typing import Literal

        from common.schema import Strict
        from formulations.registry import FORMULATIONS, FormulationKind


        class Secret(Strict):
            kind: Literal["secret"]
            top: int = 10


        def build(cfg, secret: int) -> dict:
            return {"secret": secret, "top": cfg.top}


        FORMULATIONS.register(FormulationKind(name="secret", config=Secret,
                                              problem_kind="guess", build=build))
        ''',
    "solvers/bisection.py": '''\
        """Toy solver: bisection on a secret, with a setting of its own (`guesses`)."""
        import numpy as np
        from pydantic import Field

        from solvers.registry import SolverBackend, register
        from solvers.result import SolveResult
        from solvers.settings import Setting

        GUESSES = Setting("guesses", int, Field(8, gt=0, description="at most this many"))


        def solve(problem, config, time_limit_s=None):
            lo, hi, n = 1, problem["top"], 0
            while lo < hi and n < config.guesses:
                mid, n = (lo + hi) // 2, n + 1
                lo, hi = (mid + 1, hi) if mid < problem["secret"] else (lo, mid)
            return SolveResult(success=lo == hi, status="found" if lo == hi else "gave up",
                               iterations=n, wall_time_s=0.0, solver_time_s=0.0,
                               objective=float(lo), constraint_violation=0.0,
                               solution=np.array([lo]))


        register(SolverBackend(name="bisection", problem_kind="guess", solve=solve,
                               availability=lambda: None, settings=(GUESSES,)))
        ''',
    "plants/oracle.py": '''\
        """Toy plant: an oracle that tells whether a guess is the secret (world 'guessing')."""
        from typing import Literal

        from common.schema import Strict
        from plants.registry import PLANTS, PlantKind


        class Oracle(Strict):
            kind: Literal["oracle"]


        PLANTS.register(PlantKind(name="oracle", config=Oracle, world="guessing",
                                  make=lambda cfg, secret: lambda guess: guess == secret))
        ''',
    "pipeline/tasks/guessing.py": '''\
        """Toy task kind: draw a secret, solve for it, ask the plant whether it was found."""
        from typing import Literal, Union

        from common.schema import Strict
        from formulations.registry import FORMULATIONS
        from pipeline.tasks.outcome import TrialOutcome
        from pipeline.tasks.registry import TASKS, TaskKind
        from plants.registry import PLANTS, plant_configs
        from solvers.registry import get_solver


        class GuessingTask(Strict):
            kind: Literal["guessing"]
            plant: Union[plant_configs("guessing")]
            record: bool = False


        def sample(task, rng):
            return {"secret": int(rng.integers(1, 101))}


        def run(condition, sample, time_limit_s):
            problem = FORMULATIONS.get("secret").build(condition.formulation, sample["secret"])
            res = get_solver(condition.solver.name).solve(problem, condition.solver)
            told = PLANTS.get(condition.task.plant.kind).make(condition.task.plant,
                                                              sample["secret"])
            found = told(int(res.solution[0]))
            return TrialOutcome(metrics={"success": found, "failure_reason": "", "status":
                                         res.status, "solver_time_s": 0.0, "iterations":
                                         res.iterations, "objective": res.objective,
                                         "constraint_violation": 0.0, "guessed": res.objective})


        TASKS.register(TaskKind(name="guessing", config=GuessingTask,
                                formulations=frozenset({"secret"}), sample=sample, run=run,
                                metrics=("guessed",)))
        ''',
}

TOY_GUESSING = textwrap.dedent('''\
    name: guessing
    seed: 1
    trials: 3
    time_limit_s: 10
    task: {kind: guessing, plant: {kind: oracle}}
    conditions:
      - {name: patient, formulation: {kind: secret, top: 100}, solver: {name: bisection}}
      - {name: hasty, formulation: {kind: secret, top: 100},
         solver: {name: bisection, guesses: 2}}
    report: {metrics: [guessed]}
    ''')


def test_a_toy_formulation_solver_plant_and_task_kind_are_one_module_each(tree):
    """Each sort of plug-in is one new module in its own layer, and a solver's own setting
    (here `guesses`) is declared in its module, taken by it and refused by the others."""
    for rel, text in TOY_MODULES.items():
        (tree / rel).write_text(textwrap.dedent(text))
    (tree / "guessing.yaml").write_text(TOY_GUESSING)
    listed = pipeline(tree, "list").stdout
    for name in ("guessing", "secret", "bisection", "oracle"):
        assert re.search(rf"^  {name}\s", listed, re.MULTILINE), (name, listed)
    run = pipeline(tree, "run", "guessing.yaml", "--workers", "1")
    assert run.returncode == 0, run.stderr[-2000:]
    rows = __import__("pandas").read_parquet(tree / "results" / "guessing" / "trials.parquet")
    found = rows.groupby("condition")["success"].mean()
    assert found["patient"] == 1.0 and found["hasty"] == 0.0  # 2 halvings cannot find 1 in 100
    assert set(rows["solver.guesses"]) == {8, 2}
    (tree / "ipopt_guessing.yaml").write_text(TOY_GUESSING.replace(
        "{name: bisection, guesses: 2}", "{name: ipopt, guesses: 2}"))
    refused = pipeline(tree, "check", "ipopt_guessing.yaml")
    assert refused.returncode == 2
    assert "guesses 2 is supported by solver 'bisection' only, not 'ipopt'" in refused.stderr


def test_a_module_that_fails_to_import_is_listed_with_its_error(tree):
    (tree / "plants" / "broken_rig.py").write_text("import no_such_package\n")
    listed = pipeline(tree, "list")
    assert listed.returncode == 0
    assert "plants.broken_rig: ModuleNotFoundError: No module named 'no_such_package'" \
        in listed.stdout


def test_list_names_every_registered_plug_in():
    out = pipeline(ROOT, "list").stdout
    for name in ("qs_planning", "qs_mpc", "probe", "qs_nlp", "qs_miqp", "ipopt", "fatrop", "sqp",
                 "snopt", "scip", "gurobi", "daqp", "motion_cone", "mujoco"):
        assert re.search(rf"^  {name}\s", out, re.MULTILINE), name


def test_every_shipped_plug_in_module_imports_in_a_fresh_process():
    """A plug-in module that fails to import (an import cycle, say) drops its kind from every
    experiment; each registry, discovered the way `pipeline check` does it, has none."""
    script = ("from pipeline.config import load_experiment\n"
              "from pipeline.tasks.registry import TASKS\n"
              "from formulations.registry import FORMULATIONS\n"
              "from plants.registry import PLANTS\n"
              "from solvers.registry import SOLVERS\n"
              "for r in (TASKS, FORMULATIONS, PLANTS, SOLVERS):\n"
              "    assert not r.broken(), r.broken()\n"
              "print(sorted(TASKS.all()))\n")
    done = subprocess.run([PY, "-c", script], cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "hw_pushing" in done.stdout and "arm_pushing" in done.stdout
