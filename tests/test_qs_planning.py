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
    from pipeline.bench import EXPERIMENT, solve_times
    exp = load_experiment(EXPERIMENT)
    goals = [qs_planning.sample(exp.conditions[0].task, trial_rng(exp.seed, i)) for i in range(2)]
    hom = solve_times(exp.condition("stc_smooth_homotopy-ipopt"), goals)
    plain = solve_times(exp.condition("stc_smooth-ipopt"), goals)
    assert hom["ok"] == plain["ok"] == 2
    assert hom["iters"] > plain["iters"]
