"""Task kinds, formulations, solvers and plants are plug-ins: a new task kind is one new
module, found, run and hashed into the cache key with no edit to any central file."""
import re
import subprocess
import sys
import textwrap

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
              "for r in (TASKS, FORMULATIONS, PLANTS):\n"
              "    assert not r.broken(), r.broken()\n"
              "print(sorted(TASKS.all()))\n")
    done = subprocess.run([PY, "-c", script], cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "hw_pushing" in done.stdout and "arm_pushing" in done.stdout
