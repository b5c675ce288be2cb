"""Values that pass the schema one by one but not together are refused at check, naming both
keys; native solver options are checked against each solver's own option list."""
import textwrap

import pytest
import yaml

from conftest import DATA
from pipeline.config import ConfigError, load_experiment
from solvers.registry import unavailable_reason

MPC = yaml.safe_load((DATA / "mpc_small.yaml").read_text())
QS = yaml.safe_load((DATA / "qs_small.yaml").read_text())


def errors(tmp_path, raw) -> str:
    path = tmp_path / "exp.yaml"
    path.write_text(yaml.safe_dump(raw))
    with pytest.raises(ConfigError) as exc:
        load_experiment(path)
    return "\n".join(exc.value.errors)


def with_task(raw, **task):
    out = yaml.safe_load(yaml.safe_dump(raw))
    out["task"].update(task)
    return out


@pytest.mark.parametrize("raw, keys", [
    (with_task(QS, limits={"py_max": 0.05}), ("limits.py_max (0.05 m)", "slider.side (0.09 m)")),
    (with_task(MPC, slider={"side": 0.06}), ("limits.py_max (0.045 m)", "slider.side (0.06 m)")),
    (with_task(MPC, perturbation=[0, 0, 0, 0.05]), ("perturbation[3]", "limits.py_max")),
    (with_task(MPC, control_period_s=4.0), ("control_period_s (4.0 s)", "horizon.n * horizon.h")),
    (with_task(MPC, success={"final_error_m": 0.2, "workspace_m": 0.1, "max_off_face_s": 0.5}),
     ("success.final_error_m", "success.workspace_m")),
    (with_task(MPC, plant={"kind": "mujoco", "support_radius_m": 0.05}),
     ("plant.support_radius_m", "slider.side")),
    (with_task(MPC, horizon={"n": 12, "h": 0.3}),
     ("formulation.sections [1, 3, 3, 3] cover 10 steps", "task.horizon.n is 12")),
    ({**QS, "report": {"baseline": "nlp"}}, ("report.baseline 'nlp' names no condition",
                                             "conditions: stc_smooth-ipopt, cc-ipopt")),
    ({**QS, "report": {"paper": {"nlp": {"time_s": 1.0}}}}, ("report.paper names 'nlp'",)),
])
def test_inconsistent_values_are_refused_naming_both_keys(tmp_path, raw, keys):
    text = errors(tmp_path, raw)
    for key in keys:
        assert key in text, text


def test_null_in_a_variant_removes_the_base_key(tmp_path):
    (tmp_path / "base.yaml").write_text(yaml.safe_dump({**QS, "report": {
        "baseline": "cc-ipopt", "paper": {"cc-ipopt": {"t": 1.0}, "gone": {"t": 2.0}}}}))
    (tmp_path / "variant.yaml").write_text(textwrap.dedent("""\
        extends: base.yaml
        name: variant
        report: {paper: {gone: null}}
        """))
    with pytest.raises(ConfigError, match="report.paper names 'gone'"):
        load_experiment(tmp_path / "base.yaml")
    assert load_experiment(tmp_path / "variant.yaml").report.paper == {"cc-ipopt": {"t": 1.0}}


def solver_condition(solver: dict, miqp: bool) -> dict:
    raw = yaml.safe_load(yaml.safe_dump(MPC))
    keep = "miqp" if miqp else "nlp_stc"
    raw["conditions"] = [c for c in raw["conditions"] if c["name"] == keep]
    raw["conditions"][0]["solver"] = solver
    return raw


@pytest.mark.parametrize("solver, miqp, said", [
    ({"name": "ipopt", "options": {"tolx": 1e-3}}, False, "No such IPOPT option: tolx"),
    ({"name": "ipopt", "options": {"mu_init": -1.0}}, False,
     '"-1" is not a valid setting for Option: mu_init'),
    ({"name": "fatrop", "options": {"tolx": 1e-3}}, False, "Fatrop option not supported: tolx"),
    ({"name": "sqp", "options": {"qpsol": "osqp", "qpsol_options": {"osqp": {"eps_abss": 1}}}},
     False, "qpsol_options.osqp.eps_abss"),
    ({"name": "sqp", "options": {"max_iterr": 3}}, False, "Unknown option: max_iterr"),
    ({"name": "snopt", "options": {"Major feasability tolerance": 1e-6}}, False,
     "Major feasability tolerance"),
    ({"name": "scip", "options": {"limits/gapp": 0.1}}, True, "no parameter 'limits/gapp'"),
    ({"name": "gurobi", "options": {"MIPGapp": 0.1}}, True, "Unknown parameter 'MIPGapp'"),
    ({"name": "daqp", "options": {"iter_limt": 5}}, True, "unknown option 'iter_limt'"),
    # a value of the wrong type, which SNOPT would take silently (2.5 sets 2, "abc" sets 0)
    ({"name": "snopt", "options": {"Major iterations limit": "abc"}}, False,
     "SNOPT option 'Major iterations limit' takes an integer, got 'abc' (str)"),
    ({"name": "snopt", "options": {"Major iterations limit": 2.5}}, False,
     "SNOPT option 'Major iterations limit' takes an integer, got 2.5 (float)"),
    ({"name": "ipopt", "options": {"acceptable_tol": "small"}}, False,
     "ipopt option 'acceptable_tol' takes a number, got 'small' (str)"),
    ({"name": "ipopt", "options": {"max_iter": 10.5}}, False,
     "ipopt option 'max_iter' takes an integer, got 10.5 (float)"),
])
def test_misspelt_native_option_is_refused_by_the_solvers_own_list(tmp_path, solver, miqp, said):
    reason = unavailable_reason(solver["name"])
    if reason:
        pytest.skip(reason)
    text = errors(tmp_path, solver_condition(solver, miqp))
    assert f"solver.options: {solver['name']} refuses these options" in text and said in text, \
        text


@pytest.mark.parametrize("solver, miqp", [
    ({"name": "ipopt", "options": {"mu_init": 1e-4, "print_level": 0}}, False),
    ({"name": "fatrop", "options": {"mu_init": 1e-4, "print_level": 0}}, False),
    ({"name": "sqp", "max_iter": 2, "real_time_iteration": True, "hessian": "gauss_newton",
      "options": {"qpsol": "hpipm", "qpsol_options": {"hpipm": {"mode": "speed_abs"}}}}, False),
    ({"name": "snopt", "options": {"Major feasibility tolerance": 1e-6}}, False),
    ({"name": "scip", "options": {"limits/gap": 0.1}}, True),
    ({"name": "gurobi", "options": {"MIPGap": 0.1}}, True),
    ({"name": "daqp", "options": {"iter_limit": 5, "hessian_regularisation": 1e-6}}, True),
])
def test_valid_native_options_pass(tmp_path, solver, miqp):
    reason = unavailable_reason(solver["name"])
    if reason:
        pytest.skip(reason)
    path = tmp_path / "exp.yaml"
    path.write_text(yaml.safe_dump(solver_condition(solver, miqp)))
    assert load_experiment(path).conditions[0].solver.options == solver["options"]


@pytest.mark.parametrize("raw", [
    MPC,
    yaml.safe_load((DATA.parent.parent / "experiments" / "hw_line.yaml").read_text()),
])
def test_a_friction_homotopy_is_refused_by_task_kinds_that_solve_once(tmp_path, raw):
    """The controllers solve each step once at eps: a homotopy there was silently ignored
    (on the hardware stage until now)."""
    raw = yaml.safe_load(yaml.safe_dump(raw))
    raw.pop("anchors", None)
    raw["conditions"] = raw["conditions"][:1]
    raw["conditions"][0]["formulation"]["friction"]["homotopy"] = [0.1]
    text = errors(tmp_path, raw)
    assert "formulation.friction.homotopy" in text and "(qs_planning)" in text, text


def test_an_exponent_without_a_dot_is_read_as_a_number(tmp_path):
    """PyYAML reads 1e-5 as a string (YAML 1.1); the experiment loader reads it as 1.0e-5."""
    raw = solver_condition({"name": "ipopt", "options": {"acceptable_tol": 0.5}}, False)
    path = tmp_path / "exp.yaml"
    path.write_text(yaml.safe_dump(raw).replace("acceptable_tol: 0.5", "acceptable_tol: 1e-5"))
    assert "acceptable_tol: 1e-5" in path.read_text()
    assert load_experiment(path).conditions[0].solver.options == {"acceptable_tol": 1e-5}
