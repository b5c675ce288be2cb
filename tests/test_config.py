"""Config errors name the file, the key path and what was expected; grids expand."""
import json
import sys
from pathlib import Path
import textwrap

import pytest

from conftest import DATA, ROOT
from pipeline.config import ConfigError, load_experiment
from pipeline.runner import UnavailableSolvers, run_experiment

BASE = (DATA / "qs_small.yaml").read_text()
HORIZON_GRID = textwrap.dedent("""\
    grids:
      - name: "stc-N{task.horizon.n}"
        base:
          formulation: {kind: qs_nlp, friction: {kind: stc, form: smooth, slack_weight: 1000}}
          solver: {name: ipopt}
        axes:
          task.horizon.n: [20, 35]
    """)  # two conditions that differ only in a task key


def write(tmp_path, text, name="exp.yaml"):
    p = tmp_path / name
    p.write_text(textwrap.dedent(text))
    return p


def errors_of(path):
    with pytest.raises(ConfigError) as exc:
        load_experiment(path)
    return exc.value.errors


def test_shipped_experiments_validate():
    for f in sorted((ROOT / "experiments").rglob("*.yaml")):
        assert load_experiment(f).conditions


def test_misspelt_key_is_named(tmp_path):
    p = write(tmp_path, BASE.replace("slack_weight: 1000}}\n    solver: {name: ipopt}\n  - name: cc",
                                     "slack_wieght: 1000}}\n    solver: {name: ipopt}\n  - name: cc"))
    errs = errors_of(p)
    assert any(str(p) in e and "slack_wieght" in e and "unknown key" in e and
               "conditions.0(stc_smooth-ipopt)" in e for e in errs), errs


def test_wrong_type_names_key_and_expectation(tmp_path):
    p = write(tmp_path, BASE.replace("trials: 2", "trials: many"))
    errs = errors_of(p)
    assert any("trials" in e and "integer" in e and "'many'" in e for e in errs), errs


def test_unknown_solver_lists_known_ones(tmp_path):
    p = write(tmp_path, BASE.replace("solver: {name: ipopt}\n  - name: cc", "solver: {name: ipopy}\n  - name: cc"))
    errs = errors_of(p)
    assert any("ipopy" in e and "known solvers" in e and "ipopt" in e and "fatrop" in e
               for e in errs), errs


def test_all_errors_reported_at_once(tmp_path):
    p = write(tmp_path, BASE.replace("trials: 2", "trials: -1").replace("seed: 11", "seed: x"))
    errs = errors_of(p)
    assert any("trials" in e for e in errs) and any("seed" in e for e in errs)


def test_solver_kind_must_match_formulation(tmp_path):
    p = write(tmp_path, BASE.replace("solver: {name: ipopt}\n  - name: cc", "solver: {name: scip}\n  - name: cc"))
    assert any("miqp" in e and "scip" in e for e in errors_of(p))


def test_grid_expands_with_named_conditions(tmp_path):
    text = BASE.split("conditions:")[0] + textwrap.dedent("""\
        grids:
          - name: "stc-{formulation.friction.eps}-{solver.name}"
            base:
              formulation: {kind: qs_nlp, friction: {kind: stc, form: smooth, slack_weight: 1000}}
            axes:
              formulation.friction.eps: [0.01, 0.001]
              solver.name: [ipopt, fatrop]
              task.horizon.n: [20]
        """)
    exp = load_experiment(write(tmp_path, text))
    names = [c.name for c in exp.conditions]
    assert names == ["stc-0.01-ipopt", "stc-0.01-fatrop", "stc-0.001-ipopt", "stc-0.001-fatrop"]
    c = exp.condition("stc-0.001-fatrop")
    assert c.formulation.friction.eps == 0.001 and c.solver.name == "fatrop"
    assert c.task.horizon.n == 20 and c.task.horizon.h == 0.1  # partial task override
    assert [c.name for c in exp.select("*-ipopt")] == ["stc-0.01-ipopt", "stc-0.001-ipopt"]


def test_check_prints_the_keys_that_tell_conditions_apart(tmp_path, capsys):
    from pipeline.cli import main
    text = BASE.split("conditions:")[0] + HORIZON_GRID
    assert main(["check", str(write(tmp_path, text))]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "task.horizon.n=20" in lines[1] and "task.horizon.n=35" in lines[2]
    assert "task.horizon.h" not in lines[1]  # equal in every condition


def test_unavailable_solver_stops_run_before_any_trial(tmp_path, monkeypatch):
    # the optional extra behind snopt (pydrake) made unimportable, as on a machine without it
    monkeypatch.setitem(sys.modules, "pydrake", None)
    monkeypatch.setitem(sys.modules, "pydrake.solvers", None)
    p = write(tmp_path, BASE.replace("solver: {name: ipopt}\n  - name: cc", "solver: {name: snopt}\n  - name: cc"))
    exp = load_experiment(p)
    with pytest.raises(UnavailableSolvers) as exc:
        run_experiment(exp, tmp_path / "out", quiet=True)
    assert "snopt" in str(exc.value) and "drake" in str(exc.value)
    assert not (tmp_path / "out" / "rows").exists()
    summary = run_experiment(exp, tmp_path / "out", trials=1, only="stc_*",
                             skip_unavailable=True, quiet=True)
    assert summary.skipped == {"stc_smooth-ipopt": summary.skipped["stc_smooth-ipopt"]}
    assert summary.computed == 0


def test_variant_extends_a_base_file(tmp_path):
    base = write(tmp_path, BASE, "base.yaml")
    variant = write(tmp_path, """\
        extends: base.yaml
        name: qs_small_variant
        task:
          horizon: {n: 20}
        """, "variant.yaml")
    exp, ref = load_experiment(variant), load_experiment(base)
    assert exp.name == "qs_small_variant" and exp.seed == ref.seed
    assert [c.name for c in exp.conditions] == [c.name for c in ref.conditions]
    assert all(c.task.horizon.n == 20 and c.task.horizon.h == 0.1 for c in exp.conditions)
    loop = write(tmp_path, "extends: loop.yaml\n", "loop.yaml")
    assert any("cycle" in e for e in errors_of(loop))


def test_variant_naming_conditions_replaces_the_base_grids_too(tmp_path):
    # regression: a variant's `conditions` replaced the base's list but the base's grids still
    # expanded, so the variant ran every grid condition of the base as well
    write(tmp_path, BASE + HORIZON_GRID, "base.yaml")
    variant = write(tmp_path, """\
        extends: base.yaml
        name: only_variant
        conditions:
          - name: only
            formulation: {kind: qs_nlp, friction: {kind: cc, slack_weight: 100}}
            solver: {name: ipopt}
        report: {baseline: null}    # the base's baseline is not among these conditions
        """, "variant.yaml")
    assert [c.name for c in load_experiment(variant).conditions] == ["only"]
    inherit = write(tmp_path, "extends: base.yaml\nname: v2\n", "v2.yaml")
    assert "stc-N35" in [c.name for c in load_experiment(inherit).conditions]


def test_variant_switching_a_tagged_section_replaces_it_whole(tmp_path):
    # regression: merging key by key kept the motion-cone plant's substep_s in a MuJoCo plant
    text = (DATA / "mpc_small.yaml").read_text().replace(
        "task:\n", "task:\n  plant: {kind: motion_cone, substep_s: 0.01}\n", 1)
    write(tmp_path, text, "base.yaml")
    variant = write(tmp_path, """\
        extends: base.yaml
        name: mujoco_variant
        task:
          plant: {kind: mujoco, support_grid: 3}
        """, "variant.yaml")
    plant = load_experiment(variant).conditions[0].task.plant
    assert plant.kind == "mujoco" and plant.support_grid == 3
    same_kind = write(tmp_path, "extends: base.yaml\nname: v2\ntask:\n  plant: {substep_s: 0.002}\n", "v2.yaml")
    plant = load_experiment(same_kind).conditions[0].task.plant
    assert plant.kind == "motion_cone" and plant.substep_s == 0.002


def test_check_piped_into_a_reader_that_stops_prints_no_traceback():
    # regression: `python -m pipeline check FILE | head -1` ended in a BrokenPipeError traceback
    import subprocess
    # `true` exits without reading, long before the CLI has imported and prints its first line
    cmd = f"{sys.executable} -m pipeline check {ROOT / 'experiments' / 'qs_planning.yaml'} | true"
    out = subprocess.run(["bash", "-c", cmd], cwd=ROOT, capture_output=True, text=True)
    assert "Traceback" not in out.stderr and "BrokenPipe" not in out.stderr, out.stderr


@pytest.mark.parametrize("key, message", [
    ("hessian: gauss_newton", "supported by solver 'sqp' only"),
    ("real_time_iteration: true", "supported by solver 'sqp' only"),
    ("constraint_block_columns: 64", "supported by solver 'snopt' only"),
    ("objective_scaling: gradient", "for solvers without their own ('fatrop', 'sqp')")])
def test_solver_specific_settings_are_refused_for_other_solvers(tmp_path, key, message):
    p = write(tmp_path, BASE.replace("solver: {name: ipopt}\n  - name: cc",
                                     "solver: {name: ipopt, " + key + "}\n  - name: cc"))
    assert any(message in e and "conditions.0(stc_smooth-ipopt)" in e
               for e in errors_of(p)), errors_of(p)


def test_initial_solver_is_refused_outside_episodes_and_for_another_problem_kind(tmp_path):
    p = write(tmp_path, BASE.replace("solver: {name: ipopt}\n  - name: cc",
                                     "solver: {name: ipopt}\n    initial_solver: {name: ipopt}"
                                     "\n  - name: cc"))
    assert any("initial_solver applies to task kinds whose trials are episodes (hw_pushing, qs_mpc)" in e and "conditions.0(stc_smooth-ipopt)" in e
               for e in errors_of(p)), errors_of(p)
    mpc = (DATA / "mpc_small.yaml").read_text().replace(
        "initial_solver: {name: ipopt,", "initial_solver: {name: scip,")
    p = write(tmp_path, mpc, "mpc.yaml")
    assert any("initial_solver 'scip' solves miqp problems" in e and "nlp_stc_rti_init" in e
               for e in errors_of(p)), errors_of(p)


def test_variant_changes_one_condition_of_its_base(tmp_path):
    write(tmp_path, (DATA / "mpc_small.yaml").read_text(), "base.yaml")
    variant = write(tmp_path, """\
        extends: base.yaml
        name: mpc_small_variant
        condition_changes:
          nlp_stc_rti:
            solver: {max_iter: 4, options: {print_status: true}}
            task: {horizon: {n: 8}}
        """, "variant.yaml")
    exp, ref = load_experiment(variant), load_experiment(tmp_path / "base.yaml")
    got, base = ({c.name: c for c in e.conditions} for e in (exp, ref))
    assert list(got) == list(base)
    changed = got["nlp_stc_rti"]
    assert changed.solver.max_iter == 4 and changed.solver.options["print_status"] is True
    assert changed.solver.options["qpsol"] == "hpipm"  # the rest of the base's options kept
    assert changed.solver.hessian == "gauss_newton" and changed.task.horizon.n == 8
    assert changed.task.horizon.h == base["nlp_stc_rti"].task.horizon.h
    assert all(got[n] == base[n] for n in base if n != "nlp_stc_rti")
    wrong = write(tmp_path, "extends: base.yaml\nname: w\ncondition_changes:\n  nlp_stc_rtx: {solver: {max_iter: 4}}\n",
                  "wrong.yaml")
    assert any("condition_changes.nlp_stc_rtx" in e and "no condition named" in e and
               "nlp_stc_rti" in e for e in errors_of(wrong)), errors_of(wrong)


def test_condition_changes_reach_the_named_condition_past_a_malformed_one(tmp_path):
    # regression: the changed condition was found by its position among the mapping entries
    # only, so a malformed entry before it shifted the change onto the condition before
    # (here IPOPT's nlp_stc, which refuses real-time iterations)
    base = (DATA / "mpc_small.yaml").read_text().replace("conditions:\n", "conditions:\n  - oops\n")
    p = write(tmp_path, base + "condition_changes:\n"
                               "  nlp_stc_rti: {solver: {real_time_iteration: true, max_iter: 4}}\n")
    errs = errors_of(p)
    assert any("conditions.0" in e for e in errs), errs
    assert not any("real_time_iteration" in e for e in errs), errs


def test_a_variant_drops_named_conditions_and_the_report_pairs_naming_them(tmp_path):
    base = (DATA / "mpc_small.yaml").read_text()
    write(tmp_path, base, "base.yaml")
    names = [c.name for c in load_experiment(tmp_path / "base.yaml").conditions]
    dropped = next(n for n in names if n != load_experiment(tmp_path / "base.yaml").report.baseline)
    variant = write(tmp_path, f"extends: base.yaml\nname: v\nreport: {{pairs: [[{names[0]}, "
                              f"{dropped}]]}}\ndrop_conditions: [{dropped}]\n", "variant.yaml")
    exp = load_experiment(variant)
    assert [c.name for c in exp.conditions] == [n for n in names if n != dropped]
    assert exp.report.pairs == []
    wrong = write(tmp_path, "extends: base.yaml\nname: w\ndrop_conditions: [nope]\n", "w.yaml")
    assert any("drop_conditions: no condition named 'nope'" in e for e in errors_of(wrong))


def test_a_variant_keeps_only_named_conditions(tmp_path):
    write(tmp_path, (DATA / "mpc_small.yaml").read_text(), "base.yaml")
    kept = load_experiment(tmp_path / "base.yaml").conditions[-1].name
    variant = write(tmp_path, f"extends: base.yaml\nname: v\nkeep_conditions: [{kept}]\n",
                    "variant.yaml")
    assert [c.name for c in load_experiment(variant).conditions] == [kept]
    wrong = write(tmp_path, "extends: base.yaml\nname: w\nkeep_conditions: [nope]\n", "w.yaml")
    assert any("keep_conditions: no condition named 'nope'" in e for e in errors_of(wrong))


def test_a_variant_of_a_selecting_base_that_replaces_the_conditions_loads(tmp_path):
    """Regression: a base's keep_conditions was applied to its variant's own conditions, so a
    variant of table1_execution_activation.yaml naming its own conditions was refused
    ("keep_conditions: no condition named ..."); the base's selectors go with its conditions,
    and a variant that keeps the base's conditions still inherits them."""
    write(tmp_path, (DATA / "mpc_small.yaml").read_text(), "base.yaml")
    first = load_experiment(tmp_path / "base.yaml").conditions[0]
    write(tmp_path, f"extends: base.yaml\nname: kept\nkeep_conditions: [{first.name}]\n",
          "kept.yaml")
    own = first.model_dump(mode="json", exclude={"task"}) | {"name": "mine"}
    variant = write(tmp_path, "extends: kept.yaml\nname: own\nreport: {baseline: mine}\n"
                              f"conditions: [{json.dumps(own)}]\n", "own.yaml")
    assert [c.name for c in load_experiment(variant).conditions] == ["mine"]
    inherits = write(tmp_path, "extends: kept.yaml\nname: same\n", "same.yaml")
    assert [c.name for c in load_experiment(inherits).conditions] == [first.name]


def test_a_variant_in_another_folder_finds_its_bases_data_files(tmp_path):
    """A data file the base names (`file: paths/letter_n.csv`) is the base's, wherever the
    variant is (regression: it was looked for beside the variant, "data file not found")."""
    letters = DATA.parent.parent / "experiments" / "hw_letters.yaml"
    variant = write(tmp_path, f"extends: {letters}\nname: my_letters\n", "mine.yaml")
    exp = load_experiment(variant)
    files = {Path(c.task.reference.file).resolve() for c in exp.conditions}
    assert files == {(letters.parent / "paths" / f"letter_{x}.csv").resolve() for x in "neu"}


def test_a_variant_that_replaces_the_conditions_drops_what_its_base_reported_of_them(tmp_path):
    """The base's paper figures and pairs about conditions the variant no longer has go with
    them (regression: the variant was refused for the base's report.paper); what the variant
    itself says is checked as ever."""
    base = (DATA / "qs_small.yaml").read_text().replace(
        "report: {baseline: cc-ipopt}",
        "report: {baseline: cc-ipopt, pairs: [[stc_smooth-ipopt, cc-ipopt]],\n"
        "         paper: {cc-ipopt: {time_avg_s: 1.0}}}")
    write(tmp_path, base, "base.yaml")
    only_stc = ("conditions:\n  - name: stc\n    formulation: {kind: qs_nlp, friction: "
                "{kind: stc, form: smooth, eps: 0.01, slack_weight: 1000}}\n"
                "    solver: {name: ipopt}\n")
    exp = load_experiment(write(tmp_path, "extends: base.yaml\nname: v\n" + only_stc, "v.yaml"))
    assert exp.report.pairs == [] and exp.report.paper == {} and exp.report.baseline is None
    own = "report: {pairs: [[stc, gone]]}\n"
    assert any("report.pairs names 'gone'" in e for e in errors_of(
        write(tmp_path, "extends: base.yaml\nname: w\n" + only_stc + own, "w.yaml")))


def test_a_variant_without_a_name_is_refused_saying_why(tmp_path):
    write(tmp_path, BASE, "base.yaml")
    nameless = write(tmp_path, "extends: base.yaml\ntrials: 1\n", "nameless.yaml")
    assert any("name: required in a variant (extends: base.yaml)" in e and
               "results/qs_small/" in e for e in errors_of(nameless))


def test_a_variant_does_not_inherit_the_figures_drawn_from_its_bases_rows(tmp_path):
    base = BASE.replace("report: {baseline: cc-ipopt}",
                        "report: {baseline: cc-ipopt, figures: [base.png]}")
    assert base != BASE
    write(tmp_path, base, "base.yaml")
    assert load_experiment(tmp_path / "base.yaml").report.figures == ["base.png"]
    variant = load_experiment(write(tmp_path, "extends: base.yaml\nname: v\n", "v.yaml"))
    assert variant.report.figures == []


def test_a_report_layout_must_be_one_its_task_kind_draws(tmp_path):
    """`report.layout` names a layout of the conditions' task kind (the arm's `table1`)."""
    bad = write(tmp_path, BASE.replace("report: {baseline: cc-ipopt}",
                                       "report: {baseline: cc-ipopt, layout: table1}"), "b.yaml")
    assert any("report.layout 'table1' is not a layout of task kind qs_planning; layouts: rows"
               in e for e in errors_of(bad))
    arm = load_experiment(ROOT / "experiments" / "table1_friction.yaml")
    assert arm.report.layout == "table1"
