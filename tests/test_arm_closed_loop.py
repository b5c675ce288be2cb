"""Closed-loop execution of an arm plan (pipeline.tasks.arm_closed_loop) on a short rotation
horizon: the remaining knots' guess, a re-plan from the measured state, and the re-plans left
out near the trial's time limit."""
import time
from pathlib import Path

import numpy as np
import pytest

from formulations.arm.cito import build, plan
from pipeline.config import load_experiment
from pipeline.tasks import arm_pushing
from functools import partial

from pipeline.tasks.arm_closed_loop import ClosedLoop, after_first_step, past_goal, remaining_guess
from pipeline.tasks.arm_closed_loop import closed_loop as run_closed_loop
from solvers.registry import get_solver

ROOT = Path(__file__).resolve().parents[1]


def closed_loop(task, cond, problem, solution, x0, goal, deadline):
    """The closed loop with the task's own plan checks."""
    return run_closed_loop(task, cond, problem, solution, x0, goal, deadline,
                           partial(arm_pushing.plan_reasons, task, goal))


@pytest.fixture(scope="module")
def still():
    """The rotation task over 4 knots with the goal at the start, its plan solved (the arm
    holds still) and the condition with symbolic derivatives (no compilation)."""
    cond = load_experiment(ROOT / "experiments" / "table1_gap_rate_friction.yaml").conditions[0]
    task = cond.task
    task = task.model_copy(update={
        "horizon": task.horizon.model_copy(update={"n": 4}),
        "replay": task.replay.model_copy(update={"closed_loop": ClosedLoop(
            every_knots=2, replan_time_limit_s=60.0, margin_s=0.0)})})
    cond = cond.model_copy(update={"task": task, "solver": cond.solver.model_copy(
        update={"derivatives": "symbolic"})})
    x0 = arm_pushing.start_state(task)
    goal = x0[12:13].copy()
    problem = build(cond.formulation, task.scene, task.horizon, task.limits, x0, goal)
    res = get_solver(cond.solver.name).solve(problem, cond.solver, 60.0)
    assert res.success, res.status
    return cond, problem, res.solution, x0, goal


def test_the_remaining_guess_is_the_plans_tail_from_the_measured_state(still):
    cond, problem, solution, x0, goal = still
    task = cond.task
    measured = x0 + 1e-3
    rest = build(cond.formulation, task.scene, task.horizon.model_copy(update={"n": 2}),
                 task.limits, measured, goal)
    w = rest.encode(remaining_guess(problem, solution, 2, measured))
    tail, whole = plan(rest, w), plan(problem, solution)
    assert tail["q"].shape == (6, 3)
    assert tail["q"][:, 0] == pytest.approx(measured[:6])
    assert tail["q"][:, 1:] == pytest.approx(whole["q"][:, 3:])
    assert tail["tau"] == pytest.approx(whole["tau"][:, 2:])
    assert tail["fn_0"] == pytest.approx(whole["fn_0"][2:])


def test_a_replan_from_the_measured_state_keeps_the_box_at_its_goal(still):
    cond, problem, solution, x0, goal = still
    m, x, _ = closed_loop(cond.task, cond, problem, solution, x0, goal, time.monotonic() + 600)
    assert (m["closed_loop_replans"], m["closed_loop_replans_failed"],
            m["closed_loop_replans_cut"]) == (1, 0, 0)
    assert m["closed_loop_success"]
    assert m["closed_loop_final_error"] < 1e-3
    assert m["closed_loop_replan_time_median_s"] > 0
    assert x.shape == (x0.size, cond.task.horizon.n + 1)


def test_no_replan_past_the_trials_time_limit_and_the_plan_runs_open_loop(still):
    cond, problem, solution, x0, goal = still
    m, x, force = closed_loop(cond.task, cond, problem, solution, x0, goal, time.monotonic())
    assert (m["closed_loop_replans"], m["closed_loop_replans_cut"]) == (0, 1)
    assert np.isnan(m["closed_loop_replan_time_median_s"])
    traj = plan(problem, solution)
    open_loop, x_open = arm_pushing.replay(cond.task, cond.task.replay.plant, traj, x0, goal)
    assert x == pytest.approx(x_open)
    assert force == pytest.approx(open_loop["contact_force"])   # the tip's force, per step


def test_until_release_no_replan_once_the_plan_carries_no_more_force(still):
    """The still plan carries no force, so its release is at knot 0: no re-plan at all."""
    cond, problem, solution, x0, goal = still
    replay = cond.task.replay
    task = cond.task.model_copy(update={"replay": replay.model_copy(update={
        "closed_loop": replay.closed_loop.model_copy(update={"until_release": True})})})
    m, _, _ = closed_loop(task, cond, problem, solution, x0, goal, time.monotonic() + 600)
    assert (m["closed_loop_replans"], m["closed_loop_replans_cut"]) == (0, 0)


def test_the_remaining_guess_slices_a_variable_repeated_within_a_stage():
    """The friction law's slack appears once per pair in every stage (the translation task
    has four pairs): its tail starts at the stage, not at the occurrence."""
    trans = load_experiment(ROOT / "experiments" / "table1_gap_rate_activation.yaml")
    c = trans.conditions[0]
    task = c.task.model_copy(update={"horizon": c.task.horizon.model_copy(update={"n": 3})})
    x0 = arm_pushing.start_state(task)
    goal = x0[12:14] + 0.1
    problem = build(c.formulation, task.scene, task.horizon, task.limits, x0, goal)
    w = np.arange(problem.w0.size, dtype=float)
    cols = problem.var_columns["slack"]
    per_stage = cols.shape[1] // 3
    assert per_stage == len(task.scene.pairs)
    rest = remaining_guess(problem, w, 1, x0)
    assert rest["slack"] == pytest.approx(w[cols[:, per_stage:]])
    assert rest["tau"] == pytest.approx(w[problem.var_columns["tau"][:, 1:]])


def test_the_closed_loop_layout_counts_goals_reached_open_and_closed_loop():
    """Two plans, one passing: open loop reaches neither, closed loop the passing one and ends
    beyond the other's goal; 20 re-plans of
    which 2 not solved and 1 rejected (for its final error and its slack); one trial's re-plans
    all within the 0.05 s budget, the other's none."""
    import pandas as pd

    from pipeline.tasks.arm_closed_loop_layout import closed_loop_layout
    exp = load_experiment(ROOT / "experiments" / "table1_closed_loop_friction.yaml")
    cond = exp.conditions[0]
    df = pd.DataFrame({
        "condition": [cond.name] * 2, "success": [True, False],
        "replay_success": [False, False], "replay_final_error": [0.2, 0.1],
        "closed_loop_success": [True, False], "closed_loop_final_error": [0.01, 0.03],
        "closed_loop_past_goal": [False, True],
        "closed_loop_replans": [10, 10], "closed_loop_replans_failed": [2, 0],
        "closed_loop_replans_rejected": [1, 0],
        "closed_loop_rejections": ["final_error 1, slack 1", ""],
        "closed_loop_replan_time_median_s": [0.2, 0.4],
        "closed_loop_replan_time_max_s": [1.0, 3.0], "closed_loop_replans_in_budget": [1.0, 0.0]})
    text = "\n".join(closed_loop_layout(df, exp))
    assert (f"| {cond.name} | 2 (1) | 0 | 0 | 0.15 | 1 | 1 | 0.02 | 1 of 1 | 10.0 | 10% | 5% | "
            "final_error 100%, slack 100% | 0.30 / 3.00 | 50% (0.05) |") in text


def test_a_checked_closed_loop_keeps_the_plan_when_the_replan_fails_the_checks(still):
    """A force tolerance no interior-point solve meets (1e-12 N out of contact): the re-plan is
    solved, its plan rejected for it, and the plan in force runs as open loop."""
    cond, problem, solution, x0, goal = still
    replay = cond.task.replay
    task = cond.task.model_copy(update={
        "success": cond.task.success.model_copy(update={"force_tol_n": 1e-12}),
        "replay": replay.model_copy(update={
            "closed_loop": replay.closed_loop.model_copy(update={"accept": "checked"})})})
    m, x, _ = closed_loop(task, cond, problem, solution, x0, goal, time.monotonic() + 600)
    assert (m["closed_loop_replans"], m["closed_loop_replans_failed"],
            m["closed_loop_replans_rejected"]) == (1, 0, 1)
    assert set(m["closed_loop_rejections"].split(", ")) == {"phantom_force 1", "friction 1", "cone 1"}
    _, x_open = arm_pushing.replay(task, task.replay.plant, plan(problem, solution), x0, goal)
    assert x == pytest.approx(x_open)


def test_checked_after_first_step_leaves_the_step_from_the_measured_state_out(still):
    """A slack at the first step (where a re-plan leaves the measured state) fails the checks
    as they are, and not from the second knot on; a slack later fails both."""
    cond, problem, solution, x0, goal = still
    task, traj = cond.task, plan(problem, solution)
    first = {**traj, "s_0": np.r_[1.0, traj["s_0"][1:]]}
    later = {**traj, "s_0": np.r_[traj["s_0"][:-1], 1.0]}
    assert "slack" in arm_pushing.plan_reasons(task, goal, first, _solved())
    assert "slack" not in arm_pushing.plan_reasons(task, goal, after_first_step(first), _solved())
    assert "slack" in arm_pushing.plan_reasons(task, goal, after_first_step(later), _solved())
    assert after_first_step(traj)["q"].shape == (6, task.horizon.n)
    assert after_first_step(traj)["tau"].shape == (6, task.horizon.n - 1)


def test_past_the_goal_is_beyond_it_along_the_way_from_the_start():
    """On the hinge (rad) and on the table (m): beyond the goal, short of it, and sideways."""
    assert past_goal(np.array([0.0]), np.array([0.6]), np.array([0.5]))
    assert not past_goal(np.array([0.0]), np.array([0.4]), np.array([0.5]))
    assert past_goal(np.array([0.0]), np.array([-0.6]), np.array([-0.5]))
    assert not past_goal(np.zeros(2), np.array([0.5, 0.1]), np.array([0.5, 0.0]))


def _solved():
    """A solve result the solver check passes."""
    from types import SimpleNamespace
    return SimpleNamespace(success=True, status="Solve_Succeeded")


def test_a_replans_measured_start_inside_the_box_is_not_a_plan_defect(still):
    """The start knot is given (measured, for a re-plan): the tip a little inside the box there,
    as MuJoCo's soft contact leaves it, is not the plan's penetration."""
    cond, problem, solution, x0, goal = still
    traj = plan(problem, solution)
    geo = arm_pushing.knot_geometry(cond.task.scene, traj["q"], traj["v"], traj["q_box"],
                                    traj["v_box"])
    geo["exterior"][0] = -0.5
    assert arm_pushing.evaluate(cond.task, traj, geo, goal)["penetration_max"] == 0.0


def test_the_layout_marks_a_count_the_rows_do_not_have():
    """Rows from before `closed_loop_replans_rejected`, `closed_loop_rejections` and
    `closed_loop_past_goal` existed: a dash, not 0% or 'none', also where another condition's
    rows have the columns."""
    import pandas as pd

    from pipeline.tasks.arm_closed_loop_layout import closed_loop_layout
    exp = load_experiment(ROOT / "experiments" / "table1_closed_loop_friction.yaml")
    cond = exp.conditions[0]
    old = {"condition": cond.name, "success": True, "replay_success": False,
           "replay_final_error": 0.2, "closed_loop_success": False,
           "closed_loop_final_error": 0.1, "closed_loop_replans": 10,
           "closed_loop_replans_failed": 1, "closed_loop_replan_time_median_s": 0.2,
           "closed_loop_replan_time_max_s": 1.0, "closed_loop_replans_in_budget": 0.0}
    new = {**old, "condition": exp.conditions[1].name, "closed_loop_replans_rejected": 2,
           "closed_loop_rejections": "slack 2", "closed_loop_past_goal": True}
    text = "\n".join(closed_loop_layout(pd.DataFrame([old, new]), exp))
    assert "| – | 10.0 | 10% | – | – | 0.20 / 1.00 |" in text
    assert "| 1 of 1 | 10.0 | 10% | 20% | slack 100% | 0.20 / 1.00 |" in text
