"""A trial's result is the same alone as after other trials in the same process."""
from conftest import ROOT
from pipeline.config import load_experiment
from pipeline.runner import build_specs
from pipeline.trial import run_trial


def test_sqp_with_osqp_gives_the_same_trial_alone_and_after_another(tmp_path):
    # regression: CasADi's SQP with OSQP keeps state in its built solver, so stc_smooth-sqp's
    # trial 1 came out different (objective 3.51559 against 3.51557) after trial 0 had run in
    # the same sandbox process; which trials a process runs depends on timing
    exp = load_experiment(ROOT / "experiments" / "qs_planning.yaml")
    cond = exp.condition("stc_smooth-sqp")
    first, second = build_specs(exp, [cond], [0, 1], tmp_path)
    alone = run_trial(second, "local")
    run_trial(first, "local")
    after = run_trial(second, "local")
    for column in ("objective", "iterations", "constraint_violation", "final_position_error_m"):
        assert after[column] == alone[column], column
