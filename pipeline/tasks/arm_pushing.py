"""Dynamic pushing with the arm (paper section 4.1, Table 1): plan the arm's torques and the
contact forces that bring the box from rest to a random goal at rest, from the trivial guess.

Translation: the goal is a position of the box's centre on the table; rotation: an angle of the
box about its vertical joint. The plan is judged on its own residuals, independently of the
formulation: the box at its goal at rest within the tolerances, no slack or complementarity
residual above the tolerances, no force at a pair out of contact (a phantom force), Coulomb's
law at every pair in contact, and the total force on the box inside Coulomb's cone around the
true contact normal (the tip's sphere against the cube, whatever pairs carry it). Each row
also reports the plan's impulse consistency (pipeline.tasks.arm_impulses), not part of success.
"""
from __future__ import annotations

import time
from functools import partial
from typing import Literal

import casadi as ca
import numpy as np
from pydantic import Field, model_validator

from formulations.arm.cito import ArmHorizon, ArmLimits, build, plan, symbolic_nlp
from formulations.arm.geometry import (box_exterior, knot_function, start_configuration, tip,
                                       unreachable_pairs)
from formulations.arm.ur3e import JOINTS, joint_limits
from formulations.arm.scene import ArmScene
from common.schema import Range, Strict
from plants.arm_box_mujoco import ArmReplayParams
from plants.registry import PLANTS
from pipeline.tasks.arm_closed_loop import CLOSED_LOOP_METRICS, ClosedLoop, closed_loop
from pipeline.tasks.arm_closed_loop_layout import closed_loop_layout
from pipeline.tasks.arm_execution import CAUSE_METRICS, CauseReplays, cause_metrics
from pipeline.tasks.arm_execution_layout import execution_layout
from pipeline.tasks.arm_impulses import ImpulseCheck, impulse_metrics
from pipeline.tasks.arm_recording import record_arm
from pipeline.tasks.arm_table1_layout import table1_layout
from pipeline.tasks.outcome import TrialOutcome, solve_columns
from pipeline.tasks.registry import TASKS, TaskKind
from solvers.compiled_stages import compile_stages
from solvers.homotopy import solve_in_turn
from solvers.registry import get_solver


class ArmGoal(Strict):
    """Uniform goal ranges: the box centre's x, y (m) for translation, its angle (rad) for
    rotation."""

    x: Range | None = None
    y: Range | None = None
    angle: Range | None = None


class ArmSuccess(Strict):
    """What a plan must meet to count as a success (besides the solver's own success)."""

    position_tol_m: float = Field(gt=0, description="box centre from its goal (translation)")
    angle_tol_rad: float = Field(gt=0, description="box angle from its goal (rotation)")
    speed_tol: float = Field(gt=0, description="final box speed, m/s or rad/s")
    slack_tol: float = Field(gt=0, description="largest slack")
    complementarity_tol: float = Field(gt=0, description="m N, largest phi * fn")
    contact_tol_m: float = Field(gt=0, description="a pair farther than this is out of contact")
    force_tol_n: float = Field(gt=0, description="largest force allowed out of contact, and "
                                                 "the friction law's tolerance")
    slip_threshold_mps: float = Field(1e-3, gt=0, description="tangential slip above this is "
                                                              "sliding")
    penetration_tol: float = Field(gt=0, description=(
        "largest depth of the tip's centre inside the box grown by the tip radius, as a "
        "fraction of the grown half side (formulations.arm.geometry.box_exterior)"))


class ArmReplay(Strict):
    """The plan replayed in MuJoCo (plants.arm_box_mujoco): `plant` with the plan's box
    joints, judged by the box's error at the plan's last knot time against the tolerances;
    `free_box` also replays it with a free box (its errors are extra columns), `servoj` with
    the arm driven as a UR controller's servoj drives it (plant.servoj; columns replay_servoj_*);
    `causes`, the failure decomposition's replays (pipeline.tasks.arm_execution), each its
    own columns; `closed_loop`, the plan executed with re-plans from the measured state
    (pipeline.tasks.arm_closed_loop)."""

    plant: ArmReplayParams = ArmReplayParams()
    position_tol_m: float = Field(gt=0)
    angle_tol_rad: float = Field(gt=0)
    free_box: bool = True
    servoj: bool = False
    causes: CauseReplays | None = None
    closed_loop: ClosedLoop | None = None


class ArmPushingTask(Strict):
    """Plan a dynamic push of the box by the arm to a random goal, judged on the plan."""

    kind: Literal["arm_pushing"]
    scene: ArmScene
    horizon: ArmHorizon = ArmHorizon()
    limits: ArmLimits
    goal: ArmGoal
    success: ArmSuccess
    impulses: ImpulseCheck = ImpulseCheck()
    replay: ArmReplay | None = None
    record: bool = True

    @model_validator(mode="after")
    def _goal_matches_motion(self):
        wanted = ("x", "y") if self.scene.motion == "translation" else ("angle",)
        given = tuple(k for k in ("x", "y", "angle") if getattr(self.goal, k) is not None)
        if given != wanted:
            raise ValueError(f"goal must give {' and '.join(wanted)} for scene.motion = "
                             f"{self.scene.motion!r}, not {', '.join(given) or 'nothing'}")
        return self


def sample(task: ArmPushingTask, rng: np.random.Generator) -> dict:
    """The goal, drawn uniformly: goal_x, goal_y (m) or goal_angle (rad)."""
    if task.scene.motion == "translation":
        return {"goal_x": float(rng.uniform(task.goal.x.low, task.goal.x.high)),
                "goal_y": float(rng.uniform(task.goal.y.low, task.goal.y.high))}
    return {"goal_angle": float(rng.uniform(task.goal.angle.low, task.goal.angle.high))}


def start_state(task: ArmPushingTask) -> np.ndarray:
    """[q (6), v (6), q_box, v_box]: the arm at rest at its start configuration, the box at
    rest at its start."""
    box = start_box(task.scene)
    return np.r_[start_configuration(task.scene), np.zeros(6), box, np.zeros(len(box))]


def start_box(scene: ArmScene) -> list[float]:
    """The box's start coordinates: its centre (m) for translation, its angle (rad) else."""
    return list(scene.box.start_xy_m) if scene.motion == "translation" else [0.0]


def goal_of(task: ArmPushingTask, sample: dict) -> np.ndarray:
    if task.scene.motion == "translation":
        return np.array([sample["goal_x"], sample["goal_y"]])
    return np.array([sample["goal_angle"]])


def friction_violation(fn, ft, slip, in_contact, mu: float, slip_threshold: float) -> np.ndarray:
    """Per pair and knot (P, N): how far (N) the forces leave Coulomb's law on the pyramid
    (maximal dissipation): |ft_1| + |ft_2| <= mu fn, and where a pair in contact slides (the
    larger slip component |slip_j| above the threshold), the force at the vertex mu fn along
    sign(slip_j) t_j (the box is dragged along the tip's slip): the distance to that vertex,
    measured only along the components whose slip is clearly smaller (by the threshold) or
    whose force points against their slip."""
    l1 = np.abs(ft).sum(axis=1)
    cone = np.maximum(l1 - mu * fn, 0.0)
    speed = np.abs(slip)                                          # (P, 2, N)
    sliding = speed.max(axis=1) > slip_threshold                  # (P, N)
    dominant = speed >= speed.max(axis=1, keepdims=True) - slip_threshold
    # on a dominant component: mu fn along the slip, as far as the slip's sense is clear
    clear = speed > slip_threshold
    along = np.where(dominant & clear, np.abs(mu * fn[:, None] * np.sign(slip) - ft), 0.0)
    off = np.where(~dominant, np.abs(ft), 0.0)                    # a smaller slip: no force
    vertex = np.where(dominant.sum(axis=1) == 1, along.max(axis=1), 0.0)  # a tie: the edge
    against = np.where(clear, np.maximum(-np.sign(slip) * ft, 0.0), 0.0).max(axis=1)
    boundary = np.maximum(mu * fn - l1, 0.0)
    slide = np.maximum.reduce([vertex, off.max(axis=1), against, boundary])
    return np.where(in_contact & sliding, np.maximum(cone, slide), cone)


def cone_violation(tip, box_centre, box_angle, half: float, force, mu: float) -> np.ndarray:
    """Per knot (N,): how far (N) the total force on the box, `force` (N, 3), leaves Coulomb's
    cone around the true contact normal: the direction from the tip's centre `tip` (N, 3) to
    the nearest point of the cube (half side `half`, centred at `box_centre` (N, 3), turned by
    `box_angle` (N,) about z), whatever pairs the formulation put it on. The excess of the
    tangential part over mu times the normal part, plus any pull; the whole force if the
    centre is inside the cube."""
    c, s = np.cos(box_angle), np.sin(box_angle)
    rot = np.stack([np.stack([c, -s, 0 * c], -1), np.stack([s, c, 0 * c], -1),
                    np.tile([0.0, 0.0, 1.0], (len(c), 1))], 1)            # (N, 3, 3)
    local = np.einsum("nji,nj->ni", rot, tip - box_centre)
    nearest = np.einsum("nij,nj->ni", rot, np.clip(local, -half, half)) + box_centre
    d = nearest - tip
    dist = np.linalg.norm(d, axis=1)
    n = d / np.where(dist > 0, dist, 1.0)[:, None]
    f_n = np.einsum("ni,ni->n", force, n)
    f_t = np.linalg.norm(force - f_n[:, None] * n, axis=1)
    excess = np.maximum(f_t - mu * np.maximum(f_n, 0.0), 0.0) + np.maximum(-f_n, 0.0)
    return np.where(dist > 0, excess, np.linalg.norm(force, axis=1))


def knot_geometry(scene: ArmScene, q, v, q_box, v_box) -> dict[str, np.ndarray]:
    """Per knot (T of them): 'skeleton' (T, 3, frames), 'phi' (P, T), 'slip' (P, 2, T),
    'pair_point', 'pair_normal', 'pair_t1' (T, 3, P), 'exterior' (T,), 'box_centre' (T, 3),
    'box_angle' (T,), 'separation' (P, T: n . (v_point - v_tip), m/s)."""
    n_pairs, n = len(scene.pairs), q.shape[1]
    out = knot_function(scene).map(n)(q, v, q_box, v_box)
    arr = [np.asarray(o) for o in out]

    def per_knot(a, rows):  # (rows, cols * n), a block of cols per knot -> (n, rows, cols)
        return a.reshape(rows, -1, n, order="F").transpose(2, 0, 1)

    z = scene.table_height_m + 0.5 * scene.box.side_m
    rotation = scene.motion == "rotation"
    centre = (np.tile([*scene.box.start_xy_m, z], (n, 1)) if rotation
              else np.c_[q_box.T, np.full(n, z)])
    return {"skeleton": per_knot(arr[1], 3), "phi": arr[2].reshape(n_pairs, n, order="F"),
            "slip": per_knot(arr[3], 2).transpose(2, 1, 0), "pair_point": per_knot(arr[4], 3),
            "pair_normal": per_knot(arr[5], 3), "pair_t1": per_knot(arr[6], 3),
            "exterior": arr[7].ravel(), "separation": arr[8].reshape(n_pairs, n, order="F"),
            "box_centre": centre,
            "box_angle": q_box[0] if rotation else np.zeros(n)}


def evaluate(task: ArmPushingTask, traj: dict, geo: dict, goal: np.ndarray) -> dict:
    """The plan's metrics from its trajectories alone (no formulation variables but forces and
    slacks) and its knot geometry; a step's forces act at its end knot."""
    scene, s = task.scene, task.success
    n_pairs = len(scene.pairs)
    phi = geo["phi"][:, 1:]                                                    # (P, N)
    slip = geo["slip"][:, :, 1:]                                               # (P, 2, N)
    fn = np.array([traj[f"fn_{c}"] for c in range(n_pairs)])                   # (P, N)
    ft = np.array([traj[f"ft_{c}"] for c in range(n_pairs)])                   # (P, 2, N)
    force = np.sqrt(fn ** 2 + (ft ** 2).sum(axis=1))
    in_contact = phi <= s.contact_tol_m
    phantom = np.where(in_contact, 0.0, force)
    viol = friction_violation(fn, ft, slip, in_contact, scene.box.mu_robot, s.slip_threshold_mps)
    slacks = np.r_[np.ravel([traj[f"s_{c}"] for c in range(n_pairs)]), traj["friction_slack"]]
    split = np.minimum(np.array([traj[f"ft_plus_{c}"] for c in range(n_pairs)]),
                       np.array([traj[f"ft_minus_{c}"] for c in range(n_pairs)]))
    on_box = sum(fn[c][:, None] * geo["pair_normal"][1:, :, c]
                 + ft[c, 0][:, None] * geo["pair_t1"][1:, :, c]
                 + ft[c, 1][:, None] * np.array([0.0, 0.0, 1.0]) for c in range(n_pairs))
    cone = cone_violation(geo["skeleton"][1:, :, -1], geo["box_centre"][1:],
                          geo["box_angle"][1:], 0.5 * scene.box.side_m, on_box,
                          scene.box.mu_robot)
    err = traj["q_box"][:, -1] - goal
    return {
        "box_final_error": float(np.linalg.norm(err)),
        "box_final_speed": float(np.linalg.norm(traj["v_box"][:, -1])),
        "slack_max": float(slacks.max(initial=0.0)),
        "complementarity_max": float((np.maximum(phi, 0.0) * fn).max()),
        "phantom_force_max_n": float(phantom.max()),
        "friction_violation_max_n": float(viol.max()),
        "contact_cone_violation_max_n": float(cone.max(initial=0.0)),
        "normal_force_max_n": float(fn.max()),
        "friction_split_max_n": float(split.max()),
        "active_pairs": int(((force > s.force_tol_n) & in_contact).any(axis=1).sum()),
        "contact_knots": int(((force > s.force_tol_n) & in_contact).any(axis=0).sum()),
        # knots 1..N: knot 0 is the given start (a re-plan's is measured, MuJoCo's soft contact
        # can put the tip a little inside the box there)
        "penetration_max": float(np.maximum(-geo["exterior"][1:], 0.0).max()),
    }


def judge(task: ArmPushingTask, res, m: dict) -> list[str]:
    """The reasons a plan fails (empty when it succeeds)."""
    return list(failed_checks(task, res, m).values())


def failed_checks(task: ArmPushingTask, res, m: dict) -> dict[str, str]:
    """The checks a plan fails, by name (solver, final_error, final_speed, slack,
    complementarity, phantom_force, friction, cone, penetration), each with its reason."""
    s = task.success
    rotation = task.scene.motion == "rotation"
    tol, unit = (s.angle_tol_rad, "rad") if rotation else (s.position_tol_m, "m")
    checks = {
        "solver": (res.success, f"solver: {res.status}"),
        "final_error": (m["box_final_error"] <= tol,
                        f"final box error {m['box_final_error']:.2e} {unit} > {tol}"),
        "final_speed": (m["box_final_speed"] <= s.speed_tol,
                        f"final box speed {m['box_final_speed']:.2e} > {s.speed_tol}"),
        "slack": (m["slack_max"] <= s.slack_tol, f"slack {m['slack_max']:.2e} > {s.slack_tol}"),
        "complementarity": (m["complementarity_max"] <= s.complementarity_tol,
                            f"phi * fn {m['complementarity_max']:.2e} > "
                            f"{s.complementarity_tol}"),
        "phantom_force": (m["phantom_force_max_n"] <= s.force_tol_n,
                          f"force {m['phantom_force_max_n']:.2e} N out of contact"),
        "friction": (m["friction_violation_max_n"] <= s.force_tol_n,
                     f"friction law violated by {m['friction_violation_max_n']:.2e} N"),
        "cone": (m["contact_cone_violation_max_n"] <= s.force_tol_n,
                 f"force {m['contact_cone_violation_max_n']:.2e} N outside the true "
                 f"contact's cone"),
        "penetration": (m["penetration_max"] <= s.penetration_tol,
                        f"tip inside the box by {m['penetration_max']:.2e} of its half side > "
                        f"{s.penetration_tol}"),
    }
    return {name: msg for name, (ok, msg) in checks.items() if not ok}


def plan_reasons(task: ArmPushingTask, goal: np.ndarray, traj: dict, res) -> dict[str, str]:
    """The checks a plan (`plan`'s trajectories, its solve's result) fails, by name, with
    their reasons."""
    geo = knot_geometry(task.scene, traj["q"], traj["v"], traj["q_box"], traj["v_box"])
    return failed_checks(task, res, evaluate(task, traj, geo, goal))


def replay(task: ArmPushingTask, params: ArmReplayParams, traj: dict, x_init: np.ndarray,
           goal: np.ndarray) -> tuple[dict, dict]:
    """Replay the plan in MuJoCo from its start: per step, the joint setpoints move to the
    plan's next knot with the step's torques as feed-forward (or its servoj targets). The
    joint error is the largest over the joints at a knot, over every knot and over the end
    knots of the steps in which a pair carries more than success.force_tol_n.
    (metrics with the tip's mean force on the box per step, `contact_force` (3, N; N, world
    frame), states (nx, N+1))."""
    plant = PLANTS.get(params.kind).make(params, task.scene, x_init)
    h, n_box = task.horizon.h, traj["q_box"].shape[0]
    states, forces = [plant.state()], []
    tilt = 0.0
    for k in range(task.horizon.n):
        plant.track(traj["q"][:, k + 1], traj["v"][:, k + 1], traj["tau"][:, k], h)
        states.append(plant.state())
        forces.append(plant.take_impulse() / h)
        tilt = max(tilt, plant.box_pose()[2])
    x = np.array(states).T
    q_box, v_box = x[12:12 + n_box], x[12 + n_box:]
    joint_error = np.abs(x[:6] - traj["q"]).max(axis=0)                  # per knot
    carrying = np.array([np.hypot(traj[f"fn_{c}"], np.linalg.norm(traj[f"ft_{c}"], axis=0))
                         for c in range(len(task.scene.pairs))]).max(axis=0) \
        > task.success.force_tol_n                                          # per step
    return {"final_error": float(np.linalg.norm(q_box[:, -1] - goal)),
            "final_speed": float(np.linalg.norm(v_box[:, -1])),
            "joint_error_max_rad": float(joint_error.max()),
            "contact_joint_error_max_rad": float(joint_error[1:][carrying].max())
            if carrying.any() else float("nan"),
            "box_tilt_max_rad": tilt, "contact_force": np.array(forces).T}, x


def replay_metrics(task: ArmPushingTask, traj: dict, x_init: np.ndarray,
                   goal: np.ndarray) -> tuple[dict, dict]:
    """The replay's row columns and its trajectories for the recording."""
    r = task.replay
    unit, tol = (("rad", r.angle_tol_rad) if task.scene.motion == "rotation"
                 else ("m", r.position_tol_m))
    m, x = replay(task, r.plant, traj, x_init, goal)
    out = {"replay_success": m["final_error"] <= tol, "replay_final_error": m["final_error"],
           "replay_final_speed": m["final_speed"],
           "replay_joint_error_max_rad": m["joint_error_max_rad"],
           "replay_contact_joint_error_max_rad": m["contact_joint_error_max_rad"]}
    n_box = traj["q_box"].shape[0]
    geo = knot_geometry(task.scene, x[:6], x[6:12], x[12:12 + n_box], x[12 + n_box:])
    trajectories = {"replay_skeleton": geo["skeleton"], "replay_box_centre": geo["box_centre"],
                    "replay_box_angle": geo["box_angle"], "replay_q_box": x[12:12 + n_box],
                    "replay_v_box": x[12 + n_box:], "replay_contact_force": m["contact_force"]}
    if r.free_box:
        free, _ = replay(task, r.plant.model_copy(update={"box_joints": "free"}), traj, x_init,
                         goal)
        out.update(replay_free_final_error=free["final_error"],
                   replay_free_box_tilt_max_rad=free["box_tilt_max_rad"])
    if r.servoj:
        servo, _ = replay(task, r.plant.model_copy(update={"drive": "servoj"}), traj, x_init,
                          goal)
        out.update(replay_servoj_success=servo["final_error"] <= tol,
                   replay_servoj_final_error=servo["final_error"],
                   replay_servoj_joint_error_max_rad=servo["joint_error_max_rad"],
                   replay_servoj_contact_joint_error_max_rad=servo[
                       "contact_joint_error_max_rad"])
    return out, trajectories


def run(condition, sample: dict, time_limit_s: float) -> TrialOutcome:
    deadline = time.monotonic() + time_limit_s
    task = condition.task
    x_init, goal = start_state(task), goal_of(task, sample)
    form, cfg = condition.formulation, condition.solver
    problem, res = solve_in_turn(
        (build(form, task.scene, task.horizon, task.limits, x_init, goal, scale)
         for scale in (*form.slack_homotopy, 1.0)), get_solver(cfg.name), cfg, time_limit_s)
    traj = plan(problem, res.solution)
    geo = knot_geometry(task.scene, traj["q"], traj["v"], traj["q_box"], traj["v_box"])
    m = evaluate(task, traj, geo, goal)
    reasons = judge(task, res, m)
    impulses = impulse_metrics(task.impulses, task.success, task.horizon.h, traj, geo,
                               [p.face for p in task.scene.pairs],
                               task.scene.motion == "rotation", form.position_update)
    unit = "rad" if task.scene.motion == "rotation" else "m"
    metrics = {
        **solve_columns(res, reasons),
        **{k: v for k, v in m.items() if k != "box_final_error"},
        "box_final_error_m": m["box_final_error"] if unit == "m" else float("nan"),
        "box_final_error_rad": m["box_final_error"] if unit == "rad" else float("nan"),
        **{f"solver_{k}": v for k, v in res.extras.items() if k != "build_time_s"},
        **impulses,
    }
    replayed = {}
    if task.replay is not None:
        replay_row, replayed = replay_metrics(task, traj, x_init, goal)
        metrics.update(replay_row)
        if task.replay.causes is not None:
            cause_row, paths = cause_metrics(task, form, traj, geo, x_init, goal)
            metrics.update(cause_row)
            replayed.update(paths)
        if task.replay.closed_loop is not None:
            loop_row, x, loop_force = closed_loop(task, condition, problem, res.solution,
                                                  x_init, goal, deadline,
                                                  partial(plan_reasons, task, goal))
            metrics.update(loop_row)
            replayed.update({"closed_loop_q_box": x[12:12 + len(goal)],
                             "closed_loop_v_box": x[12 + len(goal):],
                             "closed_loop_contact_force": loop_force})
    t = np.arange(task.horizon.n + 1) * task.horizon.h
    return TrialOutcome(metrics=metrics, trajectories={
        "time_s": t, **traj, **geo, **replayed, "goal": goal,
        "box_side_m": np.array(task.scene.box.side_m),
        "tip_radius_m": np.array(task.scene.tip.radius_m),
        "slack": np.max([traj[f"s_{c}"] for c in range(len(task.scene.pairs))], axis=0)})


def check(condition) -> None:
    """The start and every pair's point (with the box at its start) are within the arm's
    reach, the start within the joint limits and the tip outside the box; contact activation
    by the goal needs the translation task."""
    task, form = condition.task, condition.formulation
    if form.activation.task != "none" and task.scene.motion != "translation":
        raise ValueError(f"formulation.activation.task = {form.activation.task!r} needs "
                         f"task.scene.motion = 'translation' (a goal position), not "
                         f"{task.scene.motion!r}")
    try:
        far = unreachable_pairs(task.scene)
    except ValueError as exc:
        raise ValueError(f"task.scene.{exc}") from None
    _check_start(task.scene)
    if far:
        raise ValueError("task.scene.pairs: the tip cannot reach " + ", ".join(
            f"pairs[{i}] (face {task.scene.pairs[i].face}, missed by {miss:.3f} m)"
            for i, miss in far) + " with the box at box.start_xy_m from arm.base_xyz_m")


def _check_start(scene: ArmScene) -> None:
    """The start configuration within the URDF's joint limits and its tip outside the box."""
    q0, lim = start_configuration(scene), joint_limits()
    out = [f"{JOINTS[i]} {q0[i]:.3f} rad outside [{lim.lower[i]:.3f}, {lim.upper[i]:.3f}]"
           for i in range(len(JOINTS)) if not lim.lower[i] <= q0[i] <= lim.upper[i]]
    if out:
        raise ValueError("task.scene.arm.start: the start configuration leaves the joint "
                         "limits: " + "; ".join(out))
    depth = -float(box_exterior(scene, tip(scene, ca.DM(q0))[0], ca.DM(start_box(scene))))
    if depth > 0:
        raise ValueError(f"task.scene.arm.start.tip_xyz_m {list(scene.arm.start.tip_xyz_m)}: "
                         f"the tip starts inside the box at box.start_xy_m "
                         f"{list(scene.box.start_xy_m)} (by {depth:.3f} of the box's half side "
                         f"grown by the tip radius); expected a start outside it")


def prepare(condition) -> None:
    """Compile the problem's stage derivatives once, before the trials (they find them in the
    cache instead of compiling within their time limit)."""
    if condition.solver.derivatives == "compiled_stages":
        task = condition.task
        compile_stages(symbolic_nlp(condition.formulation, task.scene, task.horizon,
                                    task.limits))


METRICS = ("solver_success", "solve_wall_time_s", "build_time_s", "box_final_error_m",
           "box_final_error_rad", "box_final_speed", "slack_max", "complementarity_max",
           "phantom_force_max_n", "friction_violation_max_n", "contact_cone_violation_max_n",
           "normal_force_max_n",
           "friction_split_max_n", "active_pairs", "contact_knots", "penetration_max",
           "impulse_consistent", "impulse_contact_fraction_min",
           "impulse_separation_speed_max_mps",
           "replay_success", "replay_final_error", "replay_final_speed",
           "replay_joint_error_max_rad", "replay_contact_joint_error_max_rad",
           "replay_free_final_error", "replay_free_box_tilt_max_rad", "replay_servoj_success",
           "replay_servoj_final_error", "replay_servoj_joint_error_max_rad",
           "replay_servoj_contact_joint_error_max_rad", *CAUSE_METRICS, *CLOSED_LOOP_METRICS)

TASKS.register(TaskKind(name="arm_pushing", config=ArmPushingTask,
                        formulations=frozenset({"arm_cito"}), sample=sample, run=run,
                        metrics=METRICS, record=record_arm, check=check,
                        prepare=prepare, compute_bound=True,
                        layouts=(("table1", table1_layout), ("execution", execution_layout),
                                 ("closed_loop", closed_loop_layout))))
