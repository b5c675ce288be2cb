"""Why a Table 1 plan fails in MuJoCo: the plan replayed in ways that each remove one cause of
the replay's final error (`task.replay.causes`; the columns `cause_<mode>_final_error` and
`cause_<mode>_success`, judged by the replay's own tolerances at the plan's last knot time).

- `kinematic_arm`: MuJoCo, the arm's joints set along the plan at every simulation step, so
  there is no tracking error; the tip still meets the box through MuJoCo's contact.
- `plan_forces`: MuJoCo without the tip's contact, the box pushed by the plan's own contact
  forces (their wrench at the box's centre, world frame, each held over its step), so there is
  no contact model; the box's joints and the table's friction are MuJoCo's.
- `fine_step`: no MuJoCo, the plan's torques re-simulated in the planner's own model at the
  step h / refine (plants.arm_planner_model), so there is no discretisation of the plan's step.
- `fine_step_kinematic`: the same with the arm's joints on the plan's path (torques free), so
  that the arm's own open-loop drift is removed too and only the box's and the contacts'
  discretisation remains.
- `released`: MuJoCo without the tip's contact, the box set at the plan's state at its release
  (the knot after the last step in which a pair carries force) and left to slide, so that only
  the slide remains.

The plain replay (task.replay.plant) is the reference every mode is compared with.
"""
from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from common.schema import Strict
from plants.arm_box_mujoco import ArmBoxPlant, ArmReplayParams
from plants.arm_planner_model import PlannerModelSim
from solvers.config import SolverConfig

MODES = ("kinematic_arm", "plan_forces", "fine_step", "fine_step_kinematic", "released")


class CauseReplays(Strict):
    """The decomposition's replays (see the module's docstring): which to run, the fine step's
    refinement, its bound on every slack and the NLP solver of its sub-steps."""

    modes: tuple[Literal[MODES], ...] = MODES
    refine: int = Field(10, ge=2, description="sub-steps per plan step in `fine_step`")
    slack_max: float = Field(1e-6, gt=0, description=(
        "the fine step's bound on every slack (m N for a pair's phi fn)"))
    solver: SolverConfig = SolverConfig(name="ipopt", tol=1e-8, max_iter=200)


def release_knot(traj: dict, n_pairs: int, force_tol_n: float) -> int:
    """The knot after the last step in which a pair carries more than `force_tol_n` (N); 0 for
    a plan without force (a step's forces act at its end knot)."""
    force = np.array([np.sqrt(traj[f"fn_{c}"] ** 2 + (traj[f"ft_{c}"] ** 2).sum(axis=0))
                      for c in range(n_pairs)])                       # (P, N)
    carrying = np.flatnonzero((force > force_tol_n).any(axis=0))
    return int(carrying[-1]) + 1 if carrying.size else 0


def plan_wrench(traj: dict, geo: dict, n_pairs: int) -> tuple[np.ndarray, np.ndarray]:
    """Per step (N of them) the plan's total contact force on the box (N, 3) and its moment
    about the box's centre (N, 3), world frame, from the pairs' forces and frames at the step's
    end knot."""
    force = np.zeros((traj["tau"].shape[1], 3))
    torque = np.zeros_like(force)
    centre = geo["box_centre"][1:]
    for c in range(n_pairs):
        f = (traj[f"fn_{c}"][:, None] * geo["pair_normal"][1:, :, c]
             + traj[f"ft_{c}"][0][:, None] * geo["pair_t1"][1:, :, c]
             + traj[f"ft_{c}"][1][:, None] * np.array([0.0, 0.0, 1.0]))
        force += f
        torque += np.cross(geo["pair_point"][1:, :, c] - centre, f)
    return force, torque


def _box(plant: ArmBoxPlant, n_box: int) -> np.ndarray:
    return plant.state()[12:12 + n_box]


def replay_kinematic(task, params: ArmReplayParams, traj: dict, x_init: np.ndarray):
    """The box's coordinates at the plan's knots (n_box, N+1) with the arm set along the
    plan."""
    plant = ArmBoxPlant(task.scene, params)
    plant.reset(x_init)
    n_box = traj["q_box"].shape[0]
    path = [_box(plant, n_box)]
    for k in range(task.horizon.n):
        plant.follow(traj["q"][:, k + 1], traj["v"][:, k + 1], task.horizon.h)
        path.append(_box(plant, n_box))
    return np.array(path).T


def replay_plan_forces(task, params: ArmReplayParams, traj: dict, geo: dict,
                       x_init: np.ndarray):
    """The box's coordinates at the plan's knots (n_box, N+1) under the plan's contact
    wrench."""
    plant = ArmBoxPlant(task.scene, params, tip_contact=False)
    plant.reset(x_init)
    force, torque = plan_wrench(traj, geo, len(task.scene.pairs))
    n_box = traj["q_box"].shape[0]
    path = [_box(plant, n_box)]
    for k in range(task.horizon.n):
        plant.push(force[k], torque[k], task.horizon.h)
        path.append(_box(plant, n_box))
    return np.array(path).T


def replay_released(task, params: ArmReplayParams, traj: dict, x_init: np.ndarray):
    """The box's coordinates at the plan's knots (n_box, N+1): the plan's up to its release
    knot, then set free there at the plan's state and left alone until the last knot."""
    plant = ArmBoxPlant(task.scene, params, tip_contact=False)
    plant.reset(x_init)
    k = release_knot(traj, len(task.scene.pairs), task.success.force_tol_n)
    plant.set_box(traj["q_box"][:, k], traj["v_box"][:, k])
    n_box, zero = traj["q_box"].shape[0], np.zeros(3)
    path = [traj["q_box"][:, j] for j in range(k + 1)]
    for _ in range(k, task.horizon.n):
        plant.push(zero, zero, task.horizon.h)
        path.append(_box(plant, n_box))
    return np.array(path).T


def replay_fine_step(task, form, cfg: CauseReplays, traj: dict, x_init: np.ndarray,
                     goal: np.ndarray, kinematic: bool):
    """The box's coordinates at the plan's knots (n_box, N+1) in the planner's own model at
    h / refine, the arm under the plan's torques or (`kinematic`) on its path (NaN after a
    sub-step that fails), and the sub-steps solved."""
    sim = PlannerModelSim(form, task.scene, task.horizon, task.limits, cfg.refine, cfg.solver,
                          cfg.slack_max)
    states, solved, _ = sim.simulate(x_init, goal, traj["tau"],
                                     (traj["q"], traj["v"]) if kinematic else None)
    n_box = traj["q_box"].shape[0]
    return states[12:12 + n_box], solved


def cause_metrics(task, form, traj: dict, geo: dict, x_init: np.ndarray,
                  goal: np.ndarray) -> tuple[dict, dict]:
    """The decomposition's row columns (per mode its final error, m or rad from the goal, and
    success within the replay's tolerance; the release knot; the fine steps' sub-steps
    solved) and its trajectories (per mode `cause_<mode>_q_box`, the box's coordinates at the
    plan's knots)."""
    r, causes = task.replay, task.replay.causes
    tol = r.angle_tol_rad if task.scene.motion == "rotation" else r.position_tol_m
    params = r.plant.model_copy(update={"box_joints": "planned"})
    out = {"cause_release_knot": release_knot(traj, len(task.scene.pairs),
                                              task.success.force_tol_n)}
    paths = {}
    for mode in causes.modes:
        if mode == "kinematic_arm":
            path = replay_kinematic(task, params, traj, x_init)
        elif mode == "plan_forces":
            path = replay_plan_forces(task, params, traj, geo, x_init)
        elif mode == "released":
            path = replay_released(task, params, traj, x_init)
        else:
            path, solved = replay_fine_step(task, form, causes, traj, x_init, goal,
                                            kinematic=mode == "fine_step_kinematic")
            out[f"cause_{mode}_substeps_solved"] = solved
        err = float(np.linalg.norm(path[:, -1] - goal))
        out[f"cause_{mode}_final_error"] = err
        out[f"cause_{mode}_success"] = bool(err <= tol)
        paths[f"cause_{mode}_q_box"] = path
    return out, paths


CAUSE_METRICS = ("cause_release_knot", "cause_fine_step_substeps_solved",
                 "cause_fine_step_kinematic_substeps_solved",
                 *(f"cause_{m}_{c}" for m in MODES for c in ("final_error", "success")))
