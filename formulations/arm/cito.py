"""Contact-implicit trajectory optimisation of the arm pushing the box: the NLP (2) with contact
activation by STCs (5), distance-triggered activation (6) and friction as STC (8) or CC (1).

Knots k = 0..N, step h (s). Decision variables per stage k = 0..N-1: the state at knot k+1
(arm q, v (rad, rad/s) and box q_box, v_box (m, m/s or rad, rad/s)), joint torques tau_k (6,
N m), per contact pair c the normal force fn_c >= 0 and the tangential parts ft_plus_c,
ft_minus_c >= 0 along (t1, t2) (N), the pair's slack s_c >= 0, the friction law's slack and
auxiliaries. Backward Euler as (2b), the forces of stage k acting at knot k+1:

    q_{k+1} = q_k + h v_{k+1}
    ID(q_{k+1}, v_{k+1}, (v_{k+1} - v_k) / h) = tau_k - J_tip(q_{k+1})^T sum_c F_c
    box: M_box (v_box_{k+1} - v_box_k) / h = sum_c (generalised F_c) + support friction

with F_c = fn_c n_c + ft_1 t1_c + ft_2 t2_c the force of the tip on the box at the pair's
point (geometry in formulations.arm.geometry). Cost (2a): w1 sum_k |generalised velocity_{k+1}|^2
+ w2 sum (slacks). Per pair and stage: phi_c >= 0 (2d), phi_c fn_c <= s_c (2e), applied to every
pair at every knot: where an activation STC forces fn_c = 0 it holds trivially, so a pair
whose trigger is exactly zero (n^T d = 0: a side face, the box at its goal) keeps (2e), i.e.
counts as active. With `activation.complementarity: replaced` the pairs follow the paper's
text instead: (2e) is replaced by the on-STCs (5a), (6a), the off-STCs (5b), (6b) are hard, and
a pair whose triggers are all zero is free of any complementarity row. The tip's centre
stays outside the box grown by the tip radius, the link frames above the table, the box at its
goal at the last knot with its speed (the norm of its velocity) within a bound. With
`gap_rate` a force also needs the gap not to close over its step: fn_{k+1} (phi_k - phi_{k+1})
<= s, the pair's slack. With `landing_speed_mps` v a gap closes over a step by at most h v
plus what is left of it: phi_k - phi_{k+1} <= h v + phi_{k+1}; with `hover_gap_m` d the tip is
on a face or at least d off it: phi (d - phi) <= s; with `no_slip_gap_m` d a tip within d of a
face moves with it along the face, (1 - phi / d) |v_slip,t|^2 <= s. With `position_update:
trapezoidal` every position update (the arm's joints and the box's) is q_{k+1} = q_k + h (v_k +
v_{k+1}) / 2: under a constant deceleration (Coulomb's support friction) the box's slide is
then Coulomb's distance, where backward Euler's falls h v0 / 2 short from the speed v0; the
arm's follows the same rule so that a tip and a face moving together stay together.

The explicit form (`gaps: explicit`) writes the same equations for a stage-structured solver:
knot k+1's velocities are a stage variable v_next, x_{k+1} = (q_k + h v_next, v_next) is the
stage's gap-closing row, and every other row is a function of x_k and the stage's variables.
"""
from __future__ import annotations

from functools import lru_cache
from typing import Literal

import casadi as ca
import numpy as np
from pydantic import Field, model_validator

from formulations.arm import geometry as geo
from formulations.arm.scene import ArmScene
from formulations.arm.ur3e import JOINTS, dynamics, joint_limits
from formulations.friction import Friction, add_friction, friction_label
from formulations.nlp_builder import NlpBuilder
from formulations.registry import FORMULATIONS, FormulationKind
from common.schema import Strict
from formulations.stc import add_stc
from solvers.problems import NlpProblem


class Activation(Strict):
    """Contact activation of the robot-box pairs.

    `task`: 'state' is (5): at knot k a pair whose inward normal n points away from the goal
    (n^T d_k < 0, d_k from the box's position at knot k to the goal) has zero normal force;
    'start' is the ablation with d taken once from the start position (a fixed mask); 'none'
    keeps every pair. `distance_threshold_m`: (6), a pair farther than it has zero normal
    force. Both STCs in `form` with smoothing width `eps` (m) and the pair's slack.
    """

    task: Literal["none", "state", "start"] = "none"
    distance_threshold_m: float | None = Field(None, gt=0)
    form: Literal["literal", "smooth", "squared", "aux"] = "smooth"
    eps: float = Field(1e-2, gt=0, description="m")
    complementarity: Literal["kept", "replaced"] = Field("kept", description=(
        "'kept': (2e) on every pair and the off-STCs (5b), (6b) relaxed by the pair's slack; "
        "'replaced': as the paper writes, (2e) replaced by the on-STCs (5a) n^T d > 0 and "
        "(6a) phi < d_thresh => phi fn <= s, the off-STCs hard (no slack), so a pair whose "
        "triggers are all exactly zero (n^T d = 0) is free"))

    @property
    def triggered(self) -> bool:
        """Whether any activation STC applies."""
        return self.task != "none" or self.distance_threshold_m is not None


class ArmCitoFormulation(Strict):
    """The NLP (2) for the arm and the box; weights w1 (joint velocities) and w2 (slacks)."""

    kind: Literal["arm_cito"]
    friction: Friction
    activation: Activation = Activation()
    velocity_weight: float = Field(1.0, ge=0, description="w1")
    slack_weight: float = Field(1e4, ge=0, description="w2, the L1 weight of the pair slacks")
    slack_homotopy: tuple[float, ...] = Field((), description=(
        "factors on every slack weight (w2 and the friction law's), increasing in (0, 1): the "
        "NLP is solved at each in turn, every solve from the previous solution, before the "
        "solve at the declared weights"))
    tip_variables: bool = Field(False, description=(
        "the tip centre's position (m) and velocity (m/s) at each knot k+1, scene frame, as "
        "stage variables tied to the arm's state by equality rows (p = FK(q), v_tip = J(q) v): "
        "the same NLP lifted, every contact, clearance and friction row then reads them "
        "instead of repeating the arm's kinematics; guessed at the start state"))
    gap_rate: bool = Field(False, description=(
        "beside (2e), per pair and step the gap-rate complementarity fn_{k+1} (phi_k - "
        "phi_{k+1}) <= s: a force acts over a step only if the gap does not close during it, "
        "i.e. the tip and the face are in contact at both of its knots and move together, "
        "not across a gap that closes at the step's end (the same slack as (2e)); under "
        "`position_update: trapezoidal`, whose end velocities are not the step's displacement "
        "rate, also fn_{k+1} n . (v_point - v_tip)_{k+1} <= s: no force on a box whose point "
        "leaves the tip at the step's end (an elastic throw)"))
    landing_speed_mps: float | None = Field(None, gt=0, description=(
        "the tip's approach to a face: per pair and step, phi_k - phi_{k+1} <= h v + "
        "phi_{k+1} (m), so a gap closes over a step by at most h v (v this speed, m/s) plus "
        "the gap left at its end: the tip slows as it nears a face and meets it at no more "
        "than v, where an unplanned impact of the arm's momentum would otherwise push the box "
        "(a gap that opens, or stays, is free)"))
    hover_gap_m: float | None = Field(None, gt=0, description=(
        "no hovering: per pair and knot the tip is on the face or at least this far (m) from "
        "it, phi (d - phi) <= s (the pair's slack), where a plan that keeps the tip a "
        "fraction of a millimetre off a face it does not push is, to an arm tracking it within "
        "millimetres, pushing it"))
    no_slip_gap_m: float | None = Field(None, gt=0, description=(
        "no sliding contact: per pair and knot a tip within this distance d (m) of a face "
        "moves with the face's point along it, (1 - phi / d) |t . (v_tip - v_point)|^2 <= s "
        "(t the face's two tangents, the pair's slack in (m/s)^2; free beyond d), where a "
        "plan that slides the tip along a face it barely touches, with no force, is to an "
        "arm tracking it within a fraction of a millimetre dragging the box"))
    position_update: Literal["backward_euler", "trapezoidal"] = Field(
        "backward_euler", description=(
            "every position update (arm and box): backward Euler as (2b), q_{k+1} = q_k + h "
            "v_{k+1}, or the trapezoidal rule q_{k+1} = q_k + h (v_k + v_{k+1}) / 2, under "
            "which the box's slide at a constant deceleration is Coulomb's distance (backward "
            "Euler's is h v0 / 2 short); the velocities keep backward Euler's dynamics"))
    gaps: Literal["implicit", "explicit"] = Field("implicit", description=(
        "'implicit': backward Euler on the states of both knots, as (2b); 'explicit': the "
        "same equations with the next knot's velocities a stage variable v_next, the next "
        "state x_{k+1} = (q_k + h v_next, v_next) a gap-closing row and the dynamics path "
        "rows of (x_k, stage variables): the stage structure a Riccati solver (Fatrop) needs"))

    @model_validator(mode="after")
    def _homotopy_increasing(self):
        steps = [*self.slack_homotopy, 1.0]
        if any(not 0 < f < 1 for f in self.slack_homotopy) or \
                any(b <= a for a, b in zip(steps, steps[1:])):
            raise ValueError(f"slack_homotopy: factors increasing in (0, 1), got "
                             f"{list(self.slack_homotopy)}")
        return self


class ArmHorizon(Strict):
    n: int = Field(20, gt=0)
    h: float = Field(0.05, gt=0, description="s")


class ArmLimits(Strict):
    """Bounds beyond the URDF's: the box's speed at the last knot (the norm of its velocity,
    m/s or rad/s), the normal force (N)."""

    final_box_speed: float = Field(gt=0)
    normal_force_max_n: float | None = Field(None, gt=0)


def _box_mass_matrix(scene: ArmScene) -> np.ndarray:
    m, a = scene.box.mass_kg, scene.box.side_m
    return np.eye(2) * m if scene.motion == "translation" else np.array([[m * a * a / 6.0]])


def _box_generalised_force(scene: ArmScene, q_box, point, force) -> ca.SX:
    """The generalised force on the box's coordinates of `force` (3,) applied at `point`."""
    if scene.motion == "translation":
        return force[:2]
    arm = point - geo.box_centre(scene, q_box)
    return arm[0] * force[1] - arm[1] * force[0]


def _support_friction(scene: ArmScene, v_box) -> ca.SX:
    if scene.motion == "rotation":  # a frictionless revolute joint
        return ca.SX.zeros(1)
    b = scene.box
    speed = ca.sqrt(ca.sumsqr(v_box) + scene.support_friction.eps_mps ** 2)
    return -b.mu_ground * b.mass_kg * scene.gravity_mps2 * v_box / speed


def _state_bounds(scene: ArmScene) -> tuple[np.ndarray, np.ndarray]:
    n_box = geo.box_dofs(scene)
    lim = joint_limits()
    return (np.r_[lim.lower, -lim.velocity, np.full(2 * n_box, -np.inf)],
            np.r_[lim.upper, lim.velocity, np.full(2 * n_box, np.inf)])


def _params(b: NlpBuilder, scene: ArmScene):
    """The parameters 'x_init' (the start state), 'goal' (the box's goal coordinates) and
    'slack_scale' (a factor on every slack weight, 1 but in a homotopy's earlier solves)."""
    n_box = geo.box_dofs(scene)
    return (b.param("x_init", np.zeros(2 * len(JOINTS) + 2 * n_box)),
            b.param("goal", np.zeros(n_box)), b.param("slack_scale", np.ones(1)))


def stage_template(cfg: ArmCitoFormulation, scene: ArmScene, horizon: ArmHorizon,
                   limits: ArmLimits) -> NlpProblem:
    """One stage k -> k+1 as its own NLP, variables x_k, x_{k+1} and the stage's inputs."""
    b = NlpBuilder()
    x_init, goal, slack_scale = _params(b, scene)
    x_lb, x_ub = _state_bounds(scene)
    n_arm, n_box, h = len(JOINTS), geo.box_dofs(scene), horizon.h
    x_k = b.var("x", x_lb.size, lb=x_lb, ub=x_ub)
    if cfg.gaps == "implicit":
        x_next = b.var("x", x_lb.size, lb=x_lb, ub=x_ub)
        _add_stage(b, cfg, scene, h, limits, x_k, _split(x_next, n_arm, n_box), x_init, goal,
                   slack_scale)
    else:
        q0, v0, qb0, vb0 = _split(x_k, n_arm, n_box)
        v_lb, v_ub = x_lb[n_arm:2 * n_arm], x_ub[n_arm:2 * n_arm]
        v_next = b.var("v_next", n_arm + n_box, lb=np.r_[v_lb, np.full(n_box, -np.inf)],
                       ub=np.r_[v_ub, np.full(n_box, np.inf)])
        v1, vb1 = v_next[:n_arm], v_next[n_arm:]
        q1, qb1 = q0 + displacement(cfg, h, v0, v1), qb0 + displacement(cfg, h, vb0, vb1)
        _add_stage(b, cfg, scene, h, limits, x_k, (q1, v1, qb1, vb1), x_init, goal,
                   slack_scale)
        x_next = b.var("x", x_lb.size, lb=x_lb, ub=x_ub)
        b.gap(x_next - ca.vertcat(q1, v1, qb1, vb1))
    return b.build(structure_key="stage " + repr((cfg, scene, horizon, limits)))


@lru_cache(maxsize=16)
def symbolic_nlp(cfg: ArmCitoFormulation, scene: ArmScene, horizon: ArmHorizon,
                 limits: ArmLimits) -> NlpProblem:
    """The NLP with parameters 'x_init' and 'goal': N copies of the stage template, built once
    per structure, every goal reuses it."""
    n_arm, n_box = len(JOINTS), geo.box_dofs(scene)
    stage = stage_template(cfg, scene, horizon, limits)
    x_lb, x_ub = _state_bounds(scene)
    b = NlpBuilder()
    x_init, goal, _ = _params(b, scene)
    x_k = b.var("x", x_lb.size, lb=x_lb, ub=x_ub)
    b.equal(x_k - x_init, tag="initial_state")
    for _ in range(horizon.n):
        x_k = b.repeat(stage, {"x": [x_k]})["x"][1]
        b.end_stage()
    _, _, q_box, v_box = _split(x_k, n_arm, n_box)
    b.equal(q_box - goal, tag="goal")
    b.at_most(ca.sumsqr(v_box) - limits.final_box_speed ** 2)  # the box's speed
    return b.build(structure_key=repr((cfg, scene, horizon, limits)),
                   meta={"n": horizon.n, "h": horizon.h, "n_arm": n_arm, "n_box": n_box,
                         "pairs": len(scene.pairs)})


def _add_stage(b: NlpBuilder, cfg: ArmCitoFormulation, scene: ArmScene, h: float,
               limits: ArmLimits, x_k, next_state, x_init, goal, slack_scale) -> None:
    """Step k -> k+1: torques, forces and slacks (their weights times `slack_scale`), backward
    Euler, contact and clearance; `next_state` is knot k+1's (q, v, q_box, v_box), variables
    (the implicit form, which adds the position updates here) or expressions of x_k and v_next
    (the explicit form)."""
    n_arm, n_box = len(JOINTS), geo.box_dofs(scene)
    lim = joint_limits()
    mu = scene.box.mu_robot
    fn_max = limits.normal_force_max_n or np.inf
    tau = b.var("tau", n_arm, lb=-lim.effort, ub=lim.effort)
    q0, v0, qb0, vb0 = _split(x_k, n_arm, n_box)
    q1, v1, qb1, vb1 = next_state
    implicit = cfg.gaps == "implicit"
    start_box = x_init[2 * n_arm:2 * n_arm + n_box]
    p_tip, j_tip = geo.tip(scene, q1)
    v_tip = j_tip @ v1
    if cfg.tip_variables:
        lifted = b.var("p_tip", 3), b.var("v_tip", 3)
        b.equal(lifted[0] - p_tip, tag="tip_position")
        b.equal(lifted[1] - v_tip, tag="tip_velocity")
        p_tip, v_tip = lifted

    def tip_centre():
        """The lifted tip, or a fresh copy of FK(q1): unlifted, each distance row keeps its
        own copy, as the shipped references were made (one shared copy would change the
        derivatives' rounding and so the solvers' paths)."""
        return p_tip if cfg.tip_variables else geo.tip(scene, q1)[0]
    on_tip = ca.SX.zeros(3)
    on_box = _support_friction(scene, vb1)
    for c, pair in enumerate(scene.pairs):
        fn = b.var(f"fn_{c}", 1, lb=0.0, ub=fn_max)
        ft_plus = b.var(f"ft_plus_{c}", 2, lb=0.0)
        ft_minus = b.var(f"ft_minus_{c}", 2, lb=0.0)
        slack = b.var(f"s_{c}", 1, lb=0.0)
        b.cost += slack_scale * cfg.slack_weight * slack
        point, normal, t1, t2 = geo.pair_frame(scene, pair, qb1, p_tip)
        ft = ft_plus - ft_minus
        force = fn * normal + ft[0] * t1 + ft[1] * t2
        on_tip -= force
        on_box += _box_generalised_force(scene, qb1, point, force)
        phi = geo.pair_distance(scene, pair, tip_centre(), qb1)
        b.at_least(phi)                                   # (2d)
        slip_velocity = v_tip - geo.box_point_velocity(scene, qb1, vb1, point)
        if cfg.gap_rate or cfg.landing_speed_mps is not None:
            phi_start = geo.pair_distance(scene, pair, geo.tip(scene, q0)[0], qb0)
        if cfg.gap_rate:
            add_gap_rate(b, fn, phi_start, phi, slack)
            if cfg.position_update == "trapezoidal":
                b.at_most(fn * -ca.dot(normal, slip_velocity) - slack)   # no force separating
        if cfg.landing_speed_mps is not None:
            b.at_most(phi_start - 2 * phi - h * cfg.landing_speed_mps)   # a soft landing
        if cfg.hover_gap_m is not None:
            b.at_most(phi * (cfg.hover_gap_m - phi) - slack)            # on the face or clear
        if cfg.no_slip_gap_m is not None:
            slide = ca.dot(t1, slip_velocity) ** 2 + ca.dot(t2, slip_velocity) ** 2
            b.at_most((1 - phi / cfg.no_slip_gap_m) * slide - slack)    # moves with the face
        if cfg.activation.complementarity == "replaced" and cfg.activation.triggered:
            _add_activation_as_written(b, cfg.activation, normal, goal, qb1, start_box, scene,
                                       phi, fn, slack)
        else:
            b.at_most(phi * fn - slack)                   # (2e)
            _add_activation(b, cfg.activation, normal, goal, qb1, start_box, scene, phi, fn,
                            slack)
        add_friction(b, fn, [ft_plus[0], ft_plus[1]], [ft_minus[0], ft_minus[1]],
                     [ca.dot(t1, slip_velocity), ca.dot(t2, slip_velocity)], mu, cfg.friction,
                     slack_scale)
    if implicit:
        b.equal(q1 - q0 - displacement(cfg, h, v0, v1), tag="arm_position")
    b.equal(dynamics().inverse_dynamics(q1, v1, (v1 - v0) / h) - tau - j_tip.T @ on_tip,
            tag="arm_dynamics")
    if implicit:
        b.equal(qb1 - qb0 - displacement(cfg, h, vb0, vb1), tag="box_position")
    b.equal(_box_mass_matrix(scene) @ (vb1 - vb0) / h - on_box, tag="box_dynamics")
    b.at_least(geo.box_exterior(scene, tip_centre(), qb1))
    b.at_least(p_tip[2] - scene.table_height_m - scene.tip.radius_m)
    for link in scene.arm.link_clearance:
        b.at_least(geo.frame_position(scene, link.frame, q1)[2] - scene.table_height_m
                   - link.clearance_m)
    b.cost += cfg.velocity_weight * (ca.sumsqr(v1) + ca.sumsqr(vb1))


def displacement(cfg: ArmCitoFormulation, h: float, v_start, v_end):
    """A coordinate's displacement over one step of h (s) from its velocities at the step's
    knots (rad/s, m/s), by cfg.position_update."""
    return h * v_end if cfg.position_update == "backward_euler" else 0.5 * h * (v_start + v_end)


def add_gap_rate(b: NlpBuilder, fn, phi_start, phi_end, slack) -> None:
    """The gap rate's complementarity of one pair over one step: fn (phi_start - phi_end) <=
    slack, with phi (m) at the step's knots and fn (N) the force the step carries. Beside (2e)
    (phi_end fn <= slack, phi >= 0) it leaves a force only to a step whose gap stays closed."""
    b.at_most(fn * (phi_start - phi_end) - slack)


def _split(x, n_arm: int, n_box: int):
    return (x[:n_arm], x[n_arm:2 * n_arm], x[2 * n_arm:2 * n_arm + n_box],
            x[2 * n_arm + n_box:])


def _towards_goal(act: Activation, normal, goal, q_box, start_box, scene: ArmScene):
    """n^T d: d from the box's position (at the knot, or at the start for 'start') to the goal."""
    if scene.motion != "translation":
        raise ValueError("activation.task needs the translation task (a goal position)")
    origin = q_box if act.task == "state" else start_box
    return normal[0] * (goal[0] - origin[0]) + normal[1] * (goal[1] - origin[1])


def _add_activation(b: NlpBuilder, act: Activation, normal, goal, q_box, start_box,
                    scene: ArmScene, phi, fn, slack) -> None:
    """The activation STCs of one pair at one knot, beside (2e) (see Activation)."""
    if act.task != "none":
        towards_goal = _towards_goal(act, normal, goal, q_box, start_box, scene)
        add_stc(b, towards_goal, fn, act.form, slack, act.eps, name="sigma_task")   # (5b)
    if act.distance_threshold_m is not None:
        add_stc(b, act.distance_threshold_m - phi, fn, act.form, slack, act.eps,
                name="sigma_distance")                                            # (6b)


def _add_activation_as_written(b: NlpBuilder, act: Activation, normal, goal, q_box,
                               start_box, scene: ArmScene, phi, fn, slack) -> None:
    """(2e) replaced by the activation STCs of one pair at one knot, as the paper writes them:
    each trigger pair (5a)/(5b), (6a)/(6b) with its on-STC phi fn <= s and its hard off-STC
    fn = 0 (fn >= 0 is a bound, so fn <= 0 says it)."""
    triggers = []
    if act.task != "none":
        towards_goal = _towards_goal(act, normal, goal, q_box, start_box, scene)
        triggers.append(("task", -towards_goal, towards_goal))            # (5a), (5b)
    if act.distance_threshold_m is not None:
        d = act.distance_threshold_m
        triggers.append(("distance", phi - d, d - phi))                   # (6a), (6b)
    for name, g_on, g_off in triggers:
        add_stc(b, g_on, phi * fn - slack, act.form, 0, act.eps, name=f"sigma_{name}_on")
        add_stc(b, g_off, fn, act.form, 0, act.eps, name=f"sigma_{name}")


def build(cfg: ArmCitoFormulation, scene: ArmScene, horizon: ArmHorizon, limits: ArmLimits,
          x_init: np.ndarray, goal: np.ndarray, slack_scale: float = 1.0) -> NlpProblem:
    """The NLP of one trial from the trivial guess: every knot at the start state (the arm
    still, the box at rest where it starts; the lifted tip, if any, where the arm's start puts
    it, at rest), zero torques, forces and slacks; every slack weight times `slack_scale`."""
    base = symbolic_nlp(cfg, scene, horizon, limits)
    guess = {"x": np.repeat(np.asarray(x_init, float)[:, None], horizon.n + 1, axis=1)}
    if cfg.tip_variables:
        start_tip = np.asarray(geo.tip(scene, ca.DM(x_init[:len(JOINTS)]))[0], float)
        guess["p_tip"] = np.repeat(start_tip, horizon.n, axis=1)
    return base.with_values({"x_init": x_init, "goal": goal, "slack_scale": slack_scale},
                            guess)


def plan(problem: NlpProblem, solution: np.ndarray) -> dict[str, np.ndarray]:
    """Named trajectories of a solution: 'q', 'v' (6, N+1), 'q_box', 'v_box' (n_box, N+1),
    'tau' (6, N), and per pair c 'fn_c' (N,), 'ft_c' (2, N) (net along t1, t2), 's_c' (N,)."""
    sol = problem.decode(solution)
    n_arm, n_box = problem.meta["n_arm"], problem.meta["n_box"]
    x = sol["x"]
    out = {"q": x[:n_arm], "v": x[n_arm:2 * n_arm], "q_box": x[2 * n_arm:2 * n_arm + n_box],
           "v_box": x[2 * n_arm + n_box:], "tau": sol["tau"]}
    for c in range(problem.meta["pairs"]):
        out[f"fn_{c}"] = np.atleast_1d(sol[f"fn_{c}"])
        out[f"ft_plus_{c}"] = sol[f"ft_plus_{c}"].reshape(2, -1)
        out[f"ft_minus_{c}"] = sol[f"ft_minus_{c}"].reshape(2, -1)
        out[f"ft_{c}"] = out[f"ft_plus_{c}"] - out[f"ft_minus_{c}"]
        out[f"s_{c}"] = np.atleast_1d(sol[f"s_{c}"])
    out["friction_slack"] = np.atleast_1d(sol.get("slack", np.zeros(0)))
    return out


def label(cfg: ArmCitoFormulation) -> str:
    act = cfg.activation
    parts = [f"arm_cito/{friction_label(cfg.friction)}"]
    if act.task != "none":
        parts.append(f"ca-{act.task}")
    if act.distance_threshold_m is not None:
        parts.append(f"dist-{act.distance_threshold_m:g}")
    if act.triggered and act.complementarity == "replaced":
        parts.append("as-written")
    if cfg.tip_variables:
        parts.append("tip-variables")
    if cfg.gap_rate:
        parts.append("gap-rate")
    if cfg.landing_speed_mps is not None:
        parts.append(f"landing-{cfg.landing_speed_mps:g}")
    if cfg.hover_gap_m is not None:
        parts.append(f"hover-gap-{cfg.hover_gap_m:g}")
    if cfg.no_slip_gap_m is not None:
        parts.append(f"no-slip-gap-{cfg.no_slip_gap_m:g}")
    if cfg.position_update == "trapezoidal":
        parts.append("trapezoidal")
    if cfg.gaps == "explicit":
        parts.append("explicit")
    if cfg.slack_homotopy:
        parts.append("slack-homotopy")
    return "/".join(parts)

FORMULATIONS.register(FormulationKind(name="arm_cito", config=ArmCitoFormulation,
                                      problem_kind="nlp", build=build, plan=plan, label=label))
