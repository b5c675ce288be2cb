"""The qs_planning task end to end on one goal, including the homotopy solve strategy."""

import pytest

from conftest import DATA
from pipeline.config import ConfigError, load_experiment
from pipeline.sampling import trial_rng
from pipeline.tasks import qs_planning

HOMOTOPY = """
  - name: homotopy
    formulation: {kind: qs_nlp, friction: {kind: stc, form: smooth, eps: 0.01, slack_weight: 1000,
                                           homotopy: %s}}
    solver: {name: ipopt}
"""


def experiment(tmp_path, widths):
    text = (DATA / "qs_small.yaml").read_text().replace("conditions:\n", "conditions:" + HOMOTOPY % widths, 1)
    path = tmp_path / "exp.yaml"
    path.write_text(text)
    return load_experiment(path)


def test_homotopy_solves_each_width_and_sums_the_effort(tmp_path):
    exp = experiment(tmp_path, "[0.1, 0.03]")
    sample = qs_planning.sample(exp.conditions[0].task, trial_rng(exp.seed, 0))
    hom = qs_planning.run(exp.condition("homotopy"), sample, 30).metrics
    plain = qs_planning.run(exp.condition("stc_smooth-ipopt"), sample, 30).metrics
    assert hom["solver_homotopy_solves"] == 3 and plain["solver_homotopy_solves"] == 1
    assert hom["solver_success"] and plain["solver_success"]
    # the last solve is the same NLP as the plain condition's: the same optimum
    assert hom["objective"] == pytest.approx(plain["objective"], rel=1e-4)
    assert hom["iterations"] > 0


def test_homotopy_widths_must_decrease_to_eps(tmp_path):
    with pytest.raises(ConfigError) as exc:
        experiment(tmp_path, "[0.1, 0.005]")
    assert any("must decrease" in e and "homotopy" in e for e in exc.value.errors)


def test_bench_times_the_homotopy_as_the_task_solves_it():
    # regression: the bench solved homotopy conditions once, at the final width only
    from pipeline.bench.overhead import PLANNING
    from pipeline.bench.solves import solve_times
    exp = load_experiment(PLANNING)
    goals = [qs_planning.sample(exp.conditions[0].task, trial_rng(exp.seed, i)) for i in range(2)]
    hom = solve_times(exp.condition("stc_smooth_homotopy-ipopt"), goals)
    plain = solve_times(exp.condition("stc_smooth-ipopt"), goals)
    assert hom["ok"] == plain["ok"] == 2
    assert hom["iters"] > plain["iters"]


def test_bench_times_each_declared_variant_beside_its_condition():
    from pipeline.bench.variants import with_variants
    _, conditions = with_variants("qs_planning.yaml")
    names = [c.name for c in conditions]
    jit = names.index("stc_smooth-ipopt (planning_jit)")
    assert names[jit - 1] == "stc_smooth-ipopt" and conditions[jit].solver.jit
    _, controllers = with_variants("fig3_line.yaml")
    cold = next(c for c in controllers if c.name == "nlp_stc (mpc_no_warm_start_options)")
    assert cold.solver.options == {"print_level": 0}  # the four warm-start options removed
    assert next(c for c in controllers
                if c.name == "nlp_stc_rti (mpc_no_initial_solve)").initial_solver is None
