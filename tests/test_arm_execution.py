"""The failure decomposition's replays (pipeline.tasks.arm_execution) and the servoj drive on
hand-made cases: the box released or pushed by a wrench in MuJoCo against Coulomb's and
Newton's laws, the kinematic arm on its path, the planner's own model at its own step, the
columns of a plan that never touches the box, and servoj's declared law."""
from pathlib import Path

import numpy as np
import pytest

from arm_plans import free_motion
from formulations.arm.ur3e import dynamics, joint_limits
from pipeline.config import load_experiment
from pipeline.tasks import arm_pushing
from pipeline.tasks.arm_execution import cause_metrics, plan_wrench, release_knot
from plants.arm_box_mujoco import ArmBoxPlant, ArmReplayParams
from plants.arm_planner_model import PlannerModelSim

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def translation():
    return load_experiment(ROOT / "experiments" / "table1_execution_activation.yaml")


@pytest.fixture(scope="module")
def rotation():
    return load_experiment(ROOT / "experiments" / "table1_execution_friction.yaml")


def test_a_released_box_slides_coulombs_distance(translation):
    task = translation.conditions[0].task
    plant = ArmBoxPlant(task.scene, ArmReplayParams(), tip_contact=False)
    plant.reset(arm_pushing.start_state(task))
    start = np.array(task.scene.box.start_xy_m) + [0.1, 0.0]
    plant.set_box(start, np.array([1.0, 0.0]))
    plant.push(np.zeros(3), np.zeros(3), 2.0)
    slide = 1.0 / (2 * task.scene.box.mu_ground * task.scene.gravity_mps2)
    assert plant.state()[12] == pytest.approx(start[0] + slide, rel=0.01)
    assert plant.state()[13] == pytest.approx(start[1], abs=1e-9)


def test_a_wrench_at_the_centre_moves_the_box_as_newton_says(translation, rotation):
    task = translation.conditions[0].task
    box = task.scene.box
    plant = ArmBoxPlant(task.scene, ArmReplayParams(), tip_contact=False)
    plant.reset(arm_pushing.start_state(task))
    plant.push(np.array([10.0, 0.0, 0.0]), np.zeros(3), 0.1)
    speed = (10.0 - box.mu_ground * box.mass_kg * task.scene.gravity_mps2) / box.mass_kg * 0.1
    assert plant.state()[14] == pytest.approx(speed, rel=0.01)
    task = rotation.conditions[0].task   # the hinge: only the moment about z turns it
    box = task.scene.box
    plant = ArmBoxPlant(task.scene, ArmReplayParams(), tip_contact=False)
    plant.reset(arm_pushing.start_state(task))
    plant.push(np.array([5.0, 5.0, 0.0]), np.array([0.0, 0.0, 0.01]), 0.1)
    assert plant.state()[13] == pytest.approx(0.01 * 0.1 / (box.mass_kg * box.side_m ** 2 / 6),
                                              rel=0.01)


def test_the_kinematic_arm_is_on_its_path_at_every_knot(rotation):
    task = rotation.conditions[0].task
    x0, traj = free_motion(task)
    plant = ArmBoxPlant(task.scene, ArmReplayParams())
    plant.reset(x0)
    for k in range(task.horizon.n):
        plant.follow(traj["q"][:, k + 1], traj["v"][:, k + 1], task.horizon.h)
        assert plant.state()[:6] == pytest.approx(traj["q"][:, k + 1], abs=1e-12)


def test_the_release_knot_follows_the_last_force_and_the_wrench_its_moment(translation):
    task = translation.conditions[0].task
    x0, traj = free_motion(task)
    assert release_knot(traj, 4, 1e-2) == 0
    traj["fn_2"][7] = 1.0
    assert release_knot(traj, 4, 1e-2) == 8
    n = task.horizon.n
    geo = {"box_centre": np.zeros((n + 1, 3)), "pair_point": np.zeros((n + 1, 3, 4)),
           "pair_normal": np.zeros((n + 1, 3, 4)), "pair_t1": np.zeros((n + 1, 3, 4))}
    geo["pair_point"][:, :, 2] = [0.05, 0.02, 0.0]
    geo["pair_normal"][:, :, 2] = [-1.0, 0.0, 0.0]
    force, torque = plan_wrench(traj, geo, 4)
    assert force[7] == pytest.approx([-1.0, 0.0, 0.0])
    assert torque[7] == pytest.approx([0.0, 0.0, 0.02])  # r x F, r = (0.05, 0.02, 0)
    assert np.abs(force[np.arange(n) != 7]).max() == 0.0


def test_the_planner_model_at_its_own_step_reproduces_the_plans_states(rotation):
    """Under the torques of its own backward Euler steps and refine = 1, the simulated arm
    is the plan's."""
    cond = rotation.conditions[0]
    task = cond.task
    x0, traj = free_motion(task)
    sim = PlannerModelSim(cond.formulation, task.scene, task.horizon.model_copy(
        update={"n": 4}), task.limits, 1, task.replay.causes.solver, 1e-6)
    states, solved, status = sim.simulate(x0, np.zeros(1), traj["tau"][:, :4])
    assert solved == 4, status
    assert states[:6] == pytest.approx(traj["q"][:, :5], abs=1e-6)


def test_a_kinematic_arm_in_the_planner_model_takes_any_torque(rotation):
    """A path whose first step needs more torque than the joints have: the kinematic arm
    takes it, the box stays where it is."""
    cond = rotation.conditions[0]
    task = cond.task
    x0 = arm_pushing.start_state(task)
    h = task.horizon.h
    q = np.c_[x0[:6], x0[:6] + h * np.r_[0.0, 2.0, 0.0, 0.0, 0.0, 0.0]]
    v = np.c_[np.zeros(6), (q[:, 1] - q[:, 0]) / h]
    refine = 10
    need = np.asarray(dynamics().inverse_dynamics(q[:, 1] * 0.1 + q[:, 0] * 0.9, v[:, 1],
                                                  v[:, 1] / (h / refine))).ravel()
    assert abs(need[1]) > joint_limits().effort[1]   # the premise: beyond the limit
    sim = PlannerModelSim(cond.formulation, task.scene, task.horizon.model_copy(
        update={"n": 1}), task.limits, refine, task.replay.causes.solver, 1e-6)
    states, solved, status = sim.simulate(x0, np.zeros(1), np.zeros((6, 1)), (q, v))
    assert solved == refine, status
    assert states[12:, -1] == pytest.approx(x0[12:], abs=1e-6)


def test_a_plan_that_never_touches_the_box_leaves_it_in_every_mode(rotation):
    cond = rotation.conditions[0]
    replay = cond.task.replay
    task = cond.task.model_copy(update={"replay": replay.model_copy(update={
        "causes": replay.causes.model_copy(update={"refine": 2})})})
    x0, traj = free_motion(task)
    geo = arm_pushing.knot_geometry(task.scene, traj["q"], traj["v"], traj["q_box"],
                                    traj["v_box"])
    goal = x0[12:13]
    m, paths = cause_metrics(task, cond.formulation, traj, geo, x0, goal)
    assert m["cause_release_knot"] == 0
    for mode in ("kinematic_arm", "plan_forces", "fine_step", "fine_step_kinematic",
                 "released"):
        assert m[f"cause_{mode}_final_error"] == pytest.approx(0.0, abs=1e-6), mode
        assert m[f"cause_{mode}_success"], mode
        assert paths[f"cause_{mode}_q_box"].shape == traj["q_box"].shape, mode
    assert m["cause_fine_step_substeps_solved"] == 2 * task.horizon.n


def test_servoj_holds_a_still_target_and_lags_a_ramp_by_its_lookahead(rotation):
    """The declared servoj law, a = gain (q_target - (q + lookahead v)): gravity is the
    joint servo's, so a still target holds; on a ramp at rate r the joint settles a
    lookahead times r behind it. The ramp reuses one target array, as a caller may (the
    plant once kept the caller's array as its setpoint, so each interval's target jumped:
    a lag of 0.015 rad where 0.02 is the law's)."""
    task = rotation.conditions[0].task
    params = ArmReplayParams(drive="servoj")
    x0 = arm_pushing.start_state(task)
    plant = ArmBoxPlant(task.scene, params)
    plant.reset(x0)
    plant.track(x0[:6], np.zeros(6), np.zeros(6), 0.5)
    assert plant.state()[:6] == pytest.approx(x0[:6], abs=1e-6)
    rate, q_ref = 0.2, x0[:6].copy()
    for _ in range(40):                                   # 2 s of a ramp on the base joint
        q_ref[0] += rate * 0.05
        plant.track(q_ref, np.zeros(6), np.zeros(6), 0.05)
    lag = q_ref[0] - plant.state()[0]
    assert lag == pytest.approx(params.servoj.lookahead_time_s * rate, rel=0.05)


def test_the_tips_impulse_on_a_free_sliding_box_is_its_momentum(translation):
    """The kinematic arm pushes the box 3 cm along +x over 0.2 s on a frictionless table: the
    tip's impulse MuJoCo reports (take_impulse) is the box's momentum."""
    from formulations.arm.geometry import inverse_kinematics
    task = translation.conditions[0].task
    scene = task.scene.model_copy(update={"box": task.scene.box.model_copy(
        update={"mu_ground": 0.0})})
    x0 = arm_pushing.start_state(task)
    start = np.array(scene.arm.start.tip_xyz_m)
    plant = ArmBoxPlant(scene, ArmReplayParams())
    plant.reset(x0)
    q, h = x0[:6], 0.02
    for k in range(1, 11):
        q_next, miss = inverse_kinematics(scene, start + [0.004 * k, 0.0, 0.0],
                                          scene.arm.start.tool_axis, q)
        assert miss < 1e-6
        plant.follow(q_next, (q_next - q) / h, h)
        q = q_next
    impulse = plant.take_impulse()
    momentum = scene.box.mass_kg * plant.state()[14]
    assert momentum > 0.01                           # it was pushed
    assert impulse[0] == pytest.approx(momentum, rel=0.02)
    assert np.abs(plant.take_impulse()).max() == 0.0   # taken: the next starts from zero


def test_the_execution_layout_gives_each_replays_error_share_and_successes(translation):
    """Two plans, the replay 0.2 m and 0.1 m off; the plan-forces replay 0.05 m and 0.05 m
    (it removes 1 - 0.05 / 0.15 of the mean error, and reaches the 2 cm goal with neither);
    a fine step that finished one plan only is compared on that plan."""
    import pandas as pd

    from pipeline.tasks.arm_execution_layout import execution_layout
    cond = translation.conditions[0]
    df = pd.DataFrame({
        "condition": [cond.name] * 2, "success": [True, False], "cause_release_knot": [6, 8],
        "replay_final_error": [0.2, 0.1], "replay_success": [False, False],
        "cause_plan_forces_final_error": [0.05, 0.05],
        "cause_plan_forces_success": [False, False],
        "cause_fine_step_final_error": [0.01, np.nan], "cause_fine_step_success": [True, False]})
    text = "\n".join(execution_layout(df, translation))
    assert "(2 plans, 1 pass every check; release knot median 7 of 20)" in text
    assert "| MuJoCo replay (PD law) | 0.15 |  | 0 of 2 | 0 of 1 |" in text
    assert "| plan forces | 0.05 | 67% | 0 of 2 | 0 of 1 |" in text
    assert "| fine step | 0.01 | 95% | 1 of 2 | 1 of 1 |" in text    # 1 - 0.01 / 0.2
