"""Receding-horizon warm starts: shifting primal and dual vectors by the elapsed time (whole
stages or between knots), and what the shifted start buys in a closed-loop episode."""
import casadi as ca
import numpy as np
import pytest

from conftest import DATA
from formulations.nlp_builder import NlpBuilder
from pipeline.config import load_experiment
from pipeline.sampling import trial_rng
from pipeline.tasks import qs_mpc
from pipeline.tasks.pushing.targets import reference
from solvers import casadi_nlp


def staged_problem(stages=3):
    """x_0..x_S with x_0 fixed, one input and one path row per stage."""
    b = NlpBuilder()
    x = b.var("x", 1)
    b.equal(x - 1.0, tag="initial_state")
    for _ in range(stages):
        u = b.var("u", 1)
        b.at_most(u - 2.0)
        x_next = b.var("x", 1)
        b.gap(x_next - x - u)
        b.end_stage()
        x = x_next
    b.cost += x * x
    return b.build("staged")


def test_shift_moves_every_variable_and_row_one_stage_on():
    prob = staged_problem()
    w = prob.encode({"x": [10, 11, 12, 13], "u": [20, 21, 22]})
    sol = prob.decode(prob.shift_variables(w))
    np.testing.assert_array_equal(sol["x"], [11, 12, 13, 13])
    np.testing.assert_array_equal(sol["u"], [21, 22, 22])
    lam = np.arange(prob.lbg.size, dtype=float)
    shifted = prob.shift_constraints(lam)
    gap, path = prob.row_groups["gap"], prob.row_groups["path"]
    for k in range(2):
        np.testing.assert_array_equal(shifted[gap[k]], lam[gap[k + 1]])
        np.testing.assert_array_equal(shifted[path[k]], lam[path[k + 1]])
    np.testing.assert_array_equal(shifted[gap[2]], lam[gap[2]])  # the last stage is kept
    init = prob.row_groups["initial_state"][0]
    np.testing.assert_array_equal(shifted[init], lam[init])       # no next stage to take from
    assert isinstance(prob.w, ca.SX)


def test_shift_by_a_third_of_a_stage_interpolates_between_knots():
    prob = staged_problem()
    w = prob.encode({"x": [10, 11, 12, 13], "u": [20, 21, 23]})
    sol = prob.decode(prob.shift_variables(w, 1 / 3))
    np.testing.assert_allclose(sol["x"], [10 + 1 / 3, 11 + 1 / 3, 12 + 1 / 3, 13])
    np.testing.assert_allclose(sol["u"], [20 + 1 / 3, 21 + 2 / 3, 23])  # the last one held
    lam = np.arange(prob.lbg.size, dtype=float) ** 2
    shifted = prob.shift_constraints(lam, 1 / 3)
    gap = prob.row_groups["gap"]
    for k in range(2):
        np.testing.assert_allclose(shifted[gap[k]], (2 * lam[gap[k]] + lam[gap[k + 1]]) / 3)
    np.testing.assert_array_equal(shifted[gap[2]], lam[gap[2]])


class Spy:
    """A solver backend that records the problems it is given and solves them for real."""

    def __init__(self, backend):
        self.backend, self.problems = backend, []

    def solve(self, problem, settings, time_limit_s=None):
        self.problems.append(problem)
        return self.backend.solve(problem, settings, time_limit_s)


def test_controller_run_every_third_of_a_stage_starts_from_its_plan_a_third_on():
    # regression: the warm start moved the last solution one whole stage h on whatever the
    # control period, so with a period of h/3 the guess lay two thirds of a stage ahead
    exp = load_experiment(DATA / "mpc_small.yaml")
    cond = exp.condition("nlp_stc")
    task = cond.task
    n, h = task.horizon.n, task.horizon.h
    x_ref, u_ref = reference(task.reference, h * np.arange(n + 1), task.slider)
    ctrl = qs_mpc.controller(cond, lambda t: u_ref[:, :n])
    spy = ctrl.backend = Spy(ctrl.backend)
    first = ctrl.solve(x_ref[:, 0], x_ref, 0.0, 0.0, 60.0)
    x_ref_next = reference(task.reference, h / 3 + h * np.arange(n + 1), task.slider)[0]
    ctrl.solve(x_ref_next[:, 0], x_ref_next, h / 3, h / 3, 60.0)  # knot 0: the measured state
    start = spy.problems[1].decode(spy.problems[1].w0)["x"]
    planned = first.horizon
    np.testing.assert_allclose(start[:, 1:-1], (2 * planned[:, 1:-1] + planned[:, 2:]) / 3)
    np.testing.assert_allclose(start[:, -1], planned[:, -1])
    assert ctrl.stages(h / 3) == 1 / 3 and ctrl.stages(h * (1 + 1e-12)) == 1.0


def test_an_episode_builds_its_solver_once():
    # regression: the per-step time budget was part of the solver's cache key, so every
    # control step built (and with JIT compiled) a new solver
    exp = load_experiment(DATA / "mpc_small.yaml")
    cond = next(c for c in exp.conditions if c.name == "nlp_stc")
    cond = cond.model_copy(update={"task": cond.task.model_copy(
        update={"horizon": cond.task.horizon.model_copy(update={"n": 9})})})
    before = len(casadi_nlp._CACHE)
    out = qs_mpc.run(cond, qs_mpc.sample(cond.task, trial_rng(exp.seed, 0)), 120.0)
    assert out.metrics["control_steps"] > 1
    assert len(casadi_nlp._CACHE) == before + 1


def test_primal_dual_warm_start_cuts_ipopt_iterations_at_the_same_tracking():
    exp = load_experiment(DATA / "mpc_small.yaml")
    cold = next(c for c in exp.conditions if c.name == "nlp_stc")
    warm_solver = cold.solver.model_copy(update={"options": {
        "warm_start_init_point": "yes", "mu_init": 1e-4, "warm_start_bound_push": 1e-6,
        "warm_start_mult_bound_push": 1e-6}})
    warm = cold.model_copy(update={"solver": warm_solver})
    sample = qs_mpc.sample(cold.task, trial_rng(exp.seed, 0))
    a, b = (qs_mpc.run(c, sample, 120.0) for c in (cold, warm))
    steps = a.metrics["control_steps"]
    # the first step has no warm start; later steps need fewer iterations
    assert b.trajectories["iterations"][1:].sum() < 0.8 * a.trajectories["iterations"][1:].sum()
    assert b.metrics["solve_fail_count"] == 0 and steps == b.metrics["control_steps"]
    assert abs(b.metrics["tracking_error_mean_m"] - a.metrics["tracking_error_mean_m"]) < 2e-3


def _advance_knot_by_knot(seq, stages):
    """advance as it was written, one knot at a time: the reference for the vectorised one."""
    from solvers.problems import _blend, _bracket
    seq = np.asarray(seq, float)
    last = seq.shape[-1] - 1
    cols = []
    for j in range(last + 1):
        lo, hi, weight = _bracket(j + stages, last)
        cols.append(_blend(seq[..., lo], seq[..., hi], weight))
    return np.stack(cols, axis=-1)


@pytest.mark.parametrize("stages", [0.0, 0.1, 1.0, 1.0 / 9.0, 2.7, 6.0, 40.0])
def test_advance_gives_the_knot_by_knot_values_exactly(stages):
    from solvers.problems import advance
    rng = np.random.default_rng(3)
    seq = rng.standard_normal((3, 2, 12))
    seq[1, 0, -1] = np.inf  # bounds and multipliers may be infinite
    seq[2, 1, 4] = -np.inf
    np.testing.assert_array_equal(advance(seq, stages), _advance_knot_by_knot(seq, stages))


@pytest.mark.parametrize("stages", [0.1, 1.0, 1.0 / 9.0, 2.7, 40.0])
def test_the_shift_in_one_gather_gives_advance_per_variable_and_tag_exactly(stages):
    from solvers.problems import advance
    b = NlpBuilder()
    x = b.var("x", 2)
    b.equal(x - 1.0, tag="initial_state")
    for _ in range(5):
        u = b.var("u", 3)
        b.at_most(u - 2.0)
        x_next = b.var("x", 2)
        b.gap(x_next - x - u[:2])
        b.end_stage()
        x = x_next
    b.cost += ca.sumsqr(x)
    prob = b.build("staged_vector")
    rng = np.random.default_rng(4)
    w = rng.standard_normal(prob.w0.size)
    w[prob.var_columns["u"][1, 3]] = np.inf  # bounds and multipliers may be infinite
    lam_g = rng.standard_normal(prob.lbg.size)
    expected_w = w.copy()
    for cols in prob.var_columns.values():
        expected_w[cols] = advance(w[cols], stages)
    expected_g = lam_g.copy()
    for rows in prob.row_columns.values():
        expected_g[rows] = advance(lam_g[rows], stages)
    np.testing.assert_array_equal(prob.shift_variables(w, stages), expected_w)
    np.testing.assert_array_equal(prob.shift_constraints(lam_g, stages), expected_g)
    started = prob.started_from(w, w, lam_g, stages)
    np.testing.assert_array_equal(started.w0, expected_w)
    np.testing.assert_array_equal(started.lam_x0, expected_w)
    np.testing.assert_array_equal(started.lam_g0, expected_g)


def test_a_problem_with_nothing_repeated_shifts_to_itself():
    b = NlpBuilder()
    x = b.var("x", 2)
    b.equal(x - 1.0, tag="initial_state")
    b.cost += ca.sumsqr(x)
    prob = b.build("nothing_repeated")
    w = np.array([3.0, 4.0])
    np.testing.assert_array_equal(prob.started_from(w, w, np.ones(2), 0.5).w0, w)
