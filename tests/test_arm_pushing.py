"""The arm pushing task (Table 1): contact activation and distance triggers on hand-made cases,
the friction law on a tangent basis, solved plans judged independently of their formulation,
the MuJoCo replay, SNOPT against IPOPT, config errors and the recording."""
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from arm_plans import free_motion
from formulations.arm import geometry as geo
from formulations.arm.cito import Activation, _add_activation, build, plan
from formulations.friction import STCFriction, add_friction
from formulations.nlp_builder import NlpBuilder
from pipeline.config import ConfigError, load_experiment
from pipeline.sampling import trial_rng
from pipeline.tasks import arm_pushing
from plants.arm_box_mujoco import ArmReplayParams
from solvers.registry import get_solver

ROOT = Path(__file__).resolve().parents[1]
TRANSLATION = ROOT / "experiments" / "table1_contact_activation.yaml"
ROTATION = ROOT / "experiments" / "table1_friction.yaml"


@pytest.fixture(scope="module")
def translation():
    return load_experiment(TRANSLATION)


@pytest.fixture(scope="module")
def rotation():
    return load_experiment(ROTATION)


def _feasible(b: NlpBuilder, values: dict[str, float]) -> bool:
    """Whether the builder's constraints hold at the named scalar values of its variables."""
    problem = b.build(structure_key="test")
    w = problem.encode({k: np.atleast_1d(v) for k, v in values.items()})
    g = np.asarray(ca.Function("g", [problem.w, problem.p], [problem.g])(w, problem.p_value)).ravel()
    return bool(np.all(g >= problem.lbg - 1e-12) and np.all(g <= problem.ubg + 1e-12))


def _activation_allows(scene, face: str, goal, task: str, fn: float) -> bool:
    """Whether a normal force fn at the pair on `face` passes the activation STC (literal, no
    slack) with the box at its start and the goal at `goal`."""
    pair = next(p for p in scene.pairs if p.face == face)
    b = NlpBuilder()
    f = b.var("fn", 1)
    q_box = ca.DM(scene.box.start_xy_m)
    _, normal, _, _ = geo.pair_frame(scene, pair, q_box)
    _add_activation(b, Activation(task=task, form="literal"), normal, ca.DM(goal), q_box, q_box,
                    scene, ca.DM(0.0), f, 0)
    return _feasible(b, {"fn": fn})


def test_activation_towards_plus_x_keeps_only_the_face_whose_normal_is_plus_x(translation):
    scene = translation.condition("ipopt_with_ca").task.scene
    goal = np.array(scene.box.start_xy_m) + [0.3, 0.0]        # d = +x
    allowed = {face: _activation_allows(scene, face, goal, "state", 1.0)
               for face in ("-x", "+x", "-y", "+y")}
    # the -x face pushes along +x; the side faces have n^T d = 0 and stay active (2e applies)
    assert allowed == {"-x": True, "+x": False, "-y": True, "+y": True}
    assert _activation_allows(scene, "+x", goal, "state", 0.0)  # a zero force is always allowed
    # without activation no pair is restricted
    assert _activation_allows(scene, "+x", goal, "none", 1.0)


def test_distance_trigger_forbids_force_beyond_the_threshold(translation):
    scene = translation.condition("ipopt_with_ca").task.scene
    act = Activation(distance_threshold_m=0.02, form="literal")
    for phi, ok in ((0.05, False), (0.01, True)):
        b = NlpBuilder()
        fn = b.var("fn", 1)
        _add_activation(b, act, ca.DM([1, 0, 0]), ca.DM([0, 0]), ca.DM([0, 0]), ca.DM([0, 0]),
                        scene, ca.DM(phi), fn, 0)
        assert _feasible(b, {"fn": 1.0}) is ok


def _as_written_allows(scene, face: str, goal, fn: float, phi: float, slack: float,
                       distance_threshold_m: float | None = None) -> bool:
    """Whether (fn, phi, s) at the pair on `face` pass the pair's contact rows when activation
    replaces (2e), as the paper writes (5) (literal STCs), the box at its start."""
    from formulations.arm.cito import _add_activation_as_written
    pair = next(p for p in scene.pairs if p.face == face)
    b = NlpBuilder()
    f, s = b.var("fn", 1), b.var("s", 1)
    q_box = ca.DM(scene.box.start_xy_m)
    _, normal, _, _ = geo.pair_frame(scene, pair, q_box)
    act = Activation(task="state", form="literal", complementarity="replaced",
                     distance_threshold_m=distance_threshold_m)
    _add_activation_as_written(b, act, normal, ca.DM(goal), q_box, q_box, scene, ca.DM(phi), f,
                               s)
    return _feasible(b, {"fn": fn, "s": slack})


def test_activation_as_written_replaces_the_complementarity_and_forbids_force_hard(translation):
    scene = translation.condition("ipopt_with_ca").task.scene
    goal = np.array(scene.box.start_xy_m) + [0.3, 0.0]        # d = +x
    # (5a) on the -x face (n^T d > 0): phi fn <= s, the slack pays for a force at a distance
    assert _as_written_allows(scene, "-x", goal, fn=1.0, phi=0.0, slack=0.0)
    assert not _as_written_allows(scene, "-x", goal, fn=1.0, phi=0.05, slack=0.0)
    assert _as_written_allows(scene, "-x", goal, fn=1.0, phi=0.05, slack=0.05)
    # (5b) on the +x face (n^T d < 0): fn = 0, hard, whatever the slack
    assert not _as_written_allows(scene, "+x", goal, fn=1.0, phi=0.0, slack=10.0)
    assert _as_written_allows(scene, "+x", goal, fn=0.0, phi=0.05, slack=0.0)
    # the side faces (n^T d = 0): both STCs off and (2e) gone, so the pair is free
    assert _as_written_allows(scene, "+y", goal, fn=1.0, phi=0.05, slack=0.0)
    # (6b) hard beyond the threshold, (6a) within it
    assert not _as_written_allows(scene, "-x", goal, fn=1.0, phi=0.05, slack=10.0,
                                  distance_threshold_m=0.02)
    assert not _as_written_allows(scene, "-x", goal, fn=1.0, phi=0.01, slack=0.0,
                                  distance_threshold_m=0.02)
    assert _as_written_allows(scene, "-x", goal, fn=1.0, phi=0.01, slack=0.01,
                              distance_threshold_m=0.02)


def test_the_kept_form_relaxes_the_off_stc_by_the_slack(translation):
    """Today's form, the contrast: (5b) on the +x face gives way to a large enough slack."""
    scene = translation.condition("ipopt_with_ca").task.scene
    goal = np.array(scene.box.start_xy_m) + [0.3, 0.0]
    pair = next(p for p in scene.pairs if p.face == "+x")
    b = NlpBuilder()
    f, s = b.var("fn", 1), b.var("s", 1)
    q_box = ca.DM(scene.box.start_xy_m)
    _, normal, _, _ = geo.pair_frame(scene, pair, q_box)
    _add_activation(b, Activation(task="state", form="literal"), normal, ca.DM(goal), q_box,
                    q_box, scene, ca.DM(0.0), f, s)
    assert _feasible(b, {"fn": 1.0, "s": 1.0})


def test_the_gap_rate_forbids_a_force_across_a_gap_that_closes_in_its_step(translation):
    """With `gap_rate` a force needs the gap closed at both of its step's knots; without it the
    stage has no such row, and (2e) alone allows a force across a gap that closes at the end."""
    from formulations.arm.cito import add_gap_rate, stage_template
    for phi_start, slack, ok in ((0.03, 0.0, False), (0.0, 0.0, True), (0.03, 0.03, True)):
        b = NlpBuilder()
        f, s = b.var("fn", 1), b.var("s", 1)
        add_gap_rate(b, f, ca.DM(phi_start), ca.DM(0.0), s)
        assert _feasible(b, {"fn": 1.0, "s": slack}) is ok
    cond = translation.condition("ipopt_with_ca")
    task, form = cond.task, cond.formulation
    rows = [stage_template(form.model_copy(update={"gap_rate": g}), task.scene, task.horizon,
                           task.limits).g.numel() for g in (False, True)]
    assert rows[1] - rows[0] == len(task.scene.pairs)


def test_stc_friction_on_a_tangent_basis_puts_the_force_on_the_slip_vertex():
    """Slipping along +t1: the force on the body is mu fn along +t1 and nothing else."""
    mu, fn = 0.6, 2.0
    for ft1, ft2, ok in ((mu * fn, 0.0, True), (0.5 * mu * fn, 0.0, False),
                         (0.5 * mu * fn, 0.5 * mu * fn, False)):
        b = NlpBuilder()
        names = ("fn", "fp1", "fp2", "fm1", "fm2")
        v = {n: b.var(n, 1) for n in names}
        add_friction(b, v["fn"], [v["fp1"], v["fp2"]], [v["fm1"], v["fm2"]],
                     [ca.DM(0.1), ca.DM(0.0)], mu, STCFriction(kind="stc", form="literal"))
        assert _feasible(b, {"fn": fn, "fp1": ft1, "fp2": ft2, "fm1": 0.0, "fm2": 0.0}) is ok


def test_cc_friction_on_a_tangent_basis_shares_one_gamma_and_takes_the_same_vertex():
    """(1) with gamma shared by the directions: slipping along +t1 at 0.1 m/s, gamma = 0.1 and
    only ft_plus along t1 may carry force."""
    from formulations.friction import CCFriction
    mu, fn = 0.6, 2.0
    for ft1, ft2, ok in ((mu * fn, 0.0, True), (0.5 * mu * fn, 0.5 * mu * fn, False)):
        b = NlpBuilder()
        v = {n: b.var(n, 1) for n in ("fn", "fp1", "fp2", "fm1", "fm2")}
        add_friction(b, v["fn"], [v["fp1"], v["fp2"]], [v["fm1"], v["fm2"]],
                     [ca.DM(0.1), ca.DM(0.0)], mu, CCFriction(kind="cc", slack_weight=0.0))
        assert _feasible(b, {"fn": fn, "fp1": ft1, "fp2": ft2, "fm1": 0.0, "fm2": 0.0,
                             "gamma": 0.1}) is ok


@pytest.fixture(scope="module")
def rotation_plan(rotation, tmp_path_factory):
    cond = rotation.condition("ipopt_cc")
    sample = arm_pushing.sample(cond.task, trial_rng(rotation.seed, 0))
    return cond, sample, arm_pushing.run(cond, sample, 120)


def test_a_solved_rotation_plan_holds_coulombs_law_at_every_knot(rotation_plan):
    cond, sample, out = rotation_plan
    m = out.metrics
    assert m["solver_success"] and m["success"], m["failure_reason"]
    assert m["friction_violation_max_n"] <= cond.task.success.force_tol_n
    assert m["box_final_error_rad"] <= cond.task.success.angle_tol_rad


@pytest.mark.parametrize("ft, slip, violation", [
    ((6.0, 0.0), (0.1, 0.0), 0.0),       # sliding along +t1: the vertex +mu fn t1
    ((-6.0, 0.0), (0.1, 0.0), 12.0),     # against the slip
    ((3.0, 3.0), (0.1, 0.0), 3.0),       # on the boundary, but off the slip's vertex
    ((3.0, 3.0), (0.1, 0.1), 0.0),       # equal slips: anywhere on the edge between them
    ((2.0, -1.0), (0.0, 0.0), 0.0),      # sticking: inside the pyramid
    ((5.0, 2.0), (0.0, 0.0), 1.0),       # sticking, outside the pyramid
])
def test_the_friction_check_is_coulombs_law_on_the_pyramid(ft, slip, violation):
    fn = np.array([[10.0]])
    got = arm_pushing.friction_violation(fn, np.array(ft).reshape(1, 2, 1),
                                         np.array(slip).reshape(1, 2, 1),
                                         np.ones((1, 1), bool), 0.6, 1e-3)
    assert got.item() == pytest.approx(violation)


@pytest.mark.slow  # real time or a long run: make test-slow
def test_a_solved_translation_plan_has_no_phantom_force(translation):
    cond = translation.condition("ipopt_with_ca")
    sample = {"goal_x": 0.656, "goal_y": -0.038}
    out = arm_pushing.run(cond, sample, 120)
    m, t = out.metrics, out.trajectories
    assert m["solver_success"], m["failure_reason"]
    assert m["phantom_force_max_n"] <= cond.task.success.force_tol_n
    # recomputed here: no pair farther than the contact tolerance carries a force
    far = t["phi"][:, 1:] > cond.task.success.contact_tol_m
    forces = np.array([np.hypot(t[f"fn_{c}"], np.linalg.norm(t[f"ft_{c}"], axis=0))
                       for c in range(4)])
    assert forces[far].max(initial=0.0) <= cond.task.success.force_tol_n
    assert m["active_pairs"] >= 1


def test_the_mujoco_replay_of_a_free_motion_plan_ends_where_the_plan_does(rotation):
    """A hand-made plan: the arm pans away from the box and back without touching it, with
    the torques of its own backward Euler steps; the replay tracks it and the box stays."""
    task = rotation.condition("ipopt_cc").task
    x0, traj = free_motion(task)
    q = traj["q"]
    m, x = arm_pushing.replay(task, ArmReplayParams(), traj, x0, np.zeros(1))
    assert np.abs(x[:6, -1] - q[:, -1]).max() < 5e-3
    assert m["final_error"] < 1e-9  # the box was never touched
    assert m["joint_error_max_rad"] < 5e-3


def test_snopt_agrees_with_ipopt_from_the_converged_point(rotation, rotation_plan):
    pytest.importorskip("pydrake")
    cond, sample, out = rotation_plan
    task = cond.task
    problem = build(cond.formulation, task.scene, task.horizon, task.limits,
                    arm_pushing.start_state(task), arm_pushing.goal_of(task, sample))
    ipopt = get_solver("ipopt").solve(problem, cond.solver, 120)
    snopt_cfg = rotation.condition("snopt_cc").solver
    snopt = get_solver("snopt").solve(problem.started_from(ipopt.solution), snopt_cfg, 120)
    assert snopt.success, snopt.status
    # IPOPT stops inside the complementarity products (slacks ~1e-6 at weight 1e4, ~1e-2 of
    # the objective), SNOPT's active set on them: the optima agree to 1%
    assert snopt.objective == pytest.approx(ipopt.objective, rel=1e-2)
    assert np.abs(plan(problem, snopt.solution)["q_box"][:, -1]
                  - plan(problem, ipopt.solution)["q_box"][:, -1]).max() < 1e-5


def _edited(tmp_path, source: Path, old: str, new: str) -> Path:
    text = source.read_text()
    assert old in text
    path = tmp_path / source.name
    path.write_text(text.replace(old, new, 1))
    return path


@pytest.mark.parametrize("source, old, new, expected", [
    (ROTATION, '- {face: "-x"}', '- {face: "-z"}', ("pairs", "face")),             # unknown face
    (ROTATION, "formulation: {kind: arm_cito, friction: *stc}",                    # CA, rotation
     "formulation: {kind: arm_cito, friction: *stc, activation: {task: state}}",
     ("activation.task", "translation")),
    (TRANSLATION, "tip_xyz_m: [0.43, 0.0, 0.05]", "tip_xyz_m: [0.95, 0.0, 0.05]",  # out of reach
     ("arm.start.tip_xyz_m", "reach")),
    (ROTATION, "stc: &stc {kind: stc, form: smooth, eps: 0.01,",                   # ignored
     "stc: &stc {kind: stc, form: smooth, eps: 0.01, homotopy: [0.1],",
     ("formulation.friction.homotopy", "qs_planning")),
    (TRANSLATION, '- {face: "-x", extent: face}',                                  # a point
     '- {face: "-x", extent: face, lateral_m: 0.02}', ("pairs", "extent: face", "lateral_m")),
    (TRANSLATION, "slack_homotopy: [1.0e-4, 1.0e-2]", "slack_homotopy: [1.0e-2, 1.0e-4]",
     ("slack_homotopy", "increasing")),                                           # decreasing
    (TRANSLATION, "tip_xyz_m: [0.43, 0.0, 0.05]", "tip_xyz_m: [0.5, 0.0, 0.05]",   # in the box
     ("arm.start.tip_xyz_m", "the tip starts inside the box")),
    (TRANSLATION, "seed_q_rad: [-0.47, -0.82, 1.95, -1.14, 1.10, -3.12]",          # wrist 3
     "seed_q_rad: [-0.47, -0.82, 1.95, -1.14, 1.10, -7.0]",                       # past -2 pi
     ("arm.start", "leaves the joint limits", "wrist_3")),
])
def test_a_bad_scene_is_refused_naming_its_keys(tmp_path, source, old, new, expected):
    with pytest.raises(ConfigError) as exc:
        load_experiment(_edited(tmp_path, source, old, new))
    assert any(all(word in e for word in expected) for e in exc.value.errors), exc.value.errors


@pytest.mark.parametrize("tip_xyz, face, point, phi", [
    ((0.43, 0.03, 0.06), "-x", (0.45, 0.03, 0.06), 0.01),        # in front of the face
    ((0.44, -0.09, 0.05), "-x", (0.45, -0.035, 0.05), np.hypot(0.01, 0.055) - 0.01),  # past it
    ((0.43, 0.0, 0.05), "-y", (0.465, -0.05, 0.05), np.hypot(0.035, 0.05) - 0.01),  # a corner
    ((0.5, 0.0, 0.15), "+x", (0.55, 0.0, 0.085), np.hypot(0.05, 0.065) - 0.01),     # above
])
def test_a_face_pair_touches_its_flat_squares_point_nearest_the_tip(translation, tip_xyz, face,
                                                                     point, phi):
    """extent: face: the contact point is the point nearest the tip of the face's square less
    its 15 mm edge margin (within the clamp's 1 mm rounding), and phi the distance to it; a
    point pair keeps its fixed point, the face's centre."""
    scene = translation.condition("ipopt_with_ca").task.scene
    got = _pair_point(scene, face, "face", tip_xyz)
    assert np.allclose(got, point, atol=1e-3), got
    assert abs(np.linalg.norm(np.asarray(tip_xyz) - got) - scene.tip.radius_m - phi) < 1e-3
    half = 0.5 * scene.box.side_m
    assert np.allclose(_pair_point(scene, face, "point", tip_xyz),
                       [0.5 + half * geo.OUTWARD[face][0], half * geo.OUTWARD[face][1], half])


def test_a_tip_on_the_boxs_edge_touches_neither_face_pair(translation):
    """The tip's sphere against the vertical edge between the -x and -y faces, its centre on
    the diagonal: a real contact there pushes along the diagonal, which neither face's normal
    is, so neither face pair may carry a force (phi > 0 for both)."""
    scene = translation.condition("ipopt_with_ca").task.scene
    r, half = scene.tip.radius_m, 0.5 * scene.box.side_m
    corner = np.array(scene.box.start_xy_m) - half
    tip_xyz = (*(corner - r / np.sqrt(2)), half)
    for face in ("-x", "-y"):
        point = _pair_point(scene, face, "face", tip_xyz)
        assert np.linalg.norm(np.asarray(tip_xyz) - point) - r > 5e-3, face


@pytest.mark.parametrize("tip, force, excess", [
    ((0.44, 0.0, 0.05), (3.0, 1.0, 0.0), 0.0),             # on the -x face, inside the cone
    ((0.44, 0.0, 0.05), (3.0, 2.5, 0.0), 2.5 - 0.6 * 3.0),  # on the -x face, outside it
    ((0.44, 0.0, 0.05), (-1.0, 0.0, 0.0), 1.0),             # pulling
    # on the vertical edge between the -x and -y faces, the centre on the diagonal: a push
    # along +y is 45 deg off the true normal, beyond atan(0.6) = 31 deg
    ((0.45 - 0.01 / np.sqrt(2), -0.05 - 0.01 / np.sqrt(2), 0.05), (0.0, 5.0, 0.0),
     5.0 * (np.sqrt(0.5) - 0.6 * np.sqrt(0.5))),
    ((0.45 - 0.01 / np.sqrt(2), -0.05 - 0.01 / np.sqrt(2), 0.05), (3.0, 3.0, 0.0), 0.0),
])
def test_the_force_is_checked_against_the_true_contacts_cone(tip, force, excess):
    """The cube at (0.5, 0, 0.05), half side 0.05 m; mu = 0.6."""
    got = arm_pushing.cone_violation(np.array([tip]), np.array([[0.5, 0.0, 0.05]]),
                                     np.zeros(1), 0.05, np.array([force]), 0.6)
    assert got[0] == pytest.approx(excess, abs=1e-9)


def _pair_point(scene, face: str, extent: str, tip_xyz) -> np.ndarray:
    """The contact point of the scene's pair on `face` made `extent`, the box at its start."""
    pairs = tuple(p.model_copy(update={"extent": extent}) for p in scene.pairs)
    pair = next(p for p in pairs if p.face == face)
    return np.asarray(geo.pair_frame(scene.model_copy(update={"pairs": pairs}), pair,
                                     ca.DM(scene.box.start_xy_m), ca.DM(tip_xyz))[0]).ravel()


def test_a_recording_holds_the_arm_the_box_the_forces_and_the_verdict(rotation_plan, tmp_path):
    from pipeline.recording import Verdict, chunks, read_application_id, read_verdict
    cond, _, out = rotation_plan
    path = tmp_path / "plan.rrd"
    verdict = Verdict.of(out.metrics, cond.task_kind.metrics, cond.task)
    cond.task_kind.record(path, "test", out.trajectories, verdict)
    entities = {c.entity_path for c in chunks(path)}
    for entity in ("/world/arm", "/world/box", "/world/tip", "/world/force/minus_x",
                   "/world/replay/arm", "/world/replay/box", "/series/normal_force",
                   "/series/torque", "/series/gap", "/series/active", "/series/slack/tolerance",
                   "/series/complementarity/tolerance", "/series/slack/friction",
                   "/series/contact_force/plan", "/series/contact_force/replay", "/verdict"):
        assert entity in entities, (entity, sorted(entities))
    assert read_verdict(path).startswith("## SUCCESS")
    assert read_application_id(path) == "stc_cip_arm_pushing"


def test_a_failed_plans_recording_names_its_failed_checks_and_their_knots(rotation_plan,
                                                                         tmp_path):
    """The plan's slack raised above its tolerance over steps 4 and 5 (knots 5 and 6) and a
    force put at a distance at step 9: the verdict says which checks fail, and where."""
    from pipeline.recording import Verdict, read_verdict
    cond, _, out = rotation_plan
    traj = {k: np.array(v, copy=True) for k, v in out.trajectories.items()}
    traj["slack"][[4, 5]] = 1.0
    traj["phi"][0, 10], traj["fn_0"][9] = 0.05, 2.0
    verdict = Verdict(False, ("slack 1.00e+00 > 0.0001",), "Solve_Succeeded", {}, cond.task)
    cond.task_kind.record(tmp_path / "plan.rrd", "test", traj, verdict)
    text = read_verdict(tmp_path / "plan.rrd")
    assert text.startswith("## FAILED")
    assert "- failed: slack 1.00e+00 > 0.0001" in text
    assert "pair slack above 0.0001 at knots 5-6" in text
    assert "-x: phi fn above 0.0001 m N at knot 10" in text
    assert "-x: force out of contact at knot 10" in text


def test_a_pair_out_of_reach_is_reported_with_its_face(tmp_path):
    """The box moved 0.35 m further out: its far face's centre is out of the arm's reach."""
    path = _edited(tmp_path, TRANSLATION, "start_xy_m: [0.5, 0.0]", "start_xy_m: [0.85, 0.0]")
    path.write_text(path.read_text().replace("tip_xyz_m: [0.43, 0.0, 0.05]",
                                             "tip_xyz_m: [0.5, 0.0, 0.05]"))
    with pytest.raises(ConfigError) as exc:
        load_experiment(path)
    assert any("pairs[1] (face +x" in e for e in exc.value.errors), exc.value.errors


def test_the_smooth_coulomb_support_friction_slides_the_box_as_mujoco_does(translation):
    """A box sent at 1 m/s stops after v0^2 / (2 mu g) in MuJoCo (Coulomb friction) and under
    the plan's box-ground law (smooth Coulomb) integrated finely; at the plan's own step
    (backward Euler, h = 0.05 s) it stops short by about h v0 / 2, the discretisation's
    share."""
    import mujoco

    from formulations.arm.cito import _support_friction
    from plants.arm_box_mujoco import build_model

    task = translation.condition("ipopt_with_ca").task
    scene = task.scene
    v_sym, v0 = ca.SX.sym("v", 2), ca.SX.sym("v0", 2)
    exact = 1.0 / (2 * scene.box.mu_ground * scene.gravity_mps2)   # v0 = 1 m/s

    def plan_distance(h: float) -> float:
        residual = ca.Function("r", [v_sym, v0], [scene.box.mass_kg * (v_sym - v0) / h
                                                  - _support_friction(scene, v_sym)])
        step = ca.rootfinder("step", "newton", residual)  # implicit in the end velocity
        v, x = np.array([1.0, 0.0]), 0.0
        for _ in range(int(round(2.0 / h))):  # 2 s: the box stops after ~0.5 s
            v = np.asarray(step(v, v)).ravel()
            x += h * v[0]
        return x

    model = build_model(scene, ArmReplayParams())
    data = mujoco.MjData(model)
    joint = model.joint("box_x")
    data.qvel[joint.dofadr[0]] = 1.0
    while data.time < 2.0:
        mujoco.mj_step(model, data)
    assert data.qpos[joint.qposadr[0]] == pytest.approx(exact, rel=0.01)
    assert plan_distance(task.horizon.h / 50) == pytest.approx(exact, rel=0.01)
    assert plan_distance(task.horizon.h) == pytest.approx(exact - task.horizon.h / 2, rel=0.01)


def test_the_final_box_speed_is_bounded_as_a_norm(translation):
    """The NLP's bound is on the speed the check reads (|v|), not per component: a final
    velocity of (0.9, 0.9) mm/s (speed 1.27 mm/s) breaks a 1 mm/s bound."""
    task = translation.condition("ipopt_with_ca").task
    cond = translation.condition("ipopt_with_ca")
    x0 = arm_pushing.start_state(task)
    problem = build(cond.formulation, task.scene, task.horizon, task.limits, x0,
                    np.array([0.7, 0.0]))
    x = np.repeat(x0[:, None], task.horizon.n + 1, axis=1)
    x[-2:, -1] = 0.9 * task.limits.final_box_speed
    w = problem.encode({"x": x})
    g = np.asarray(ca.Function("g", [problem.w, problem.p], [problem.g])(
        w, problem.p_value)).ravel()
    assert g[-1] > problem.ubg[-1]  # the last row: the final speed
    x[-2:, -1] = 0.7 * task.limits.final_box_speed
    g = np.asarray(ca.Function("g", [problem.w, problem.p], [problem.g])(
        problem.encode({"x": x}), problem.p_value)).ravel()
    assert g[-1] <= problem.ubg[-1]


def _objective_and_rows(prob, point):
    """(objective, {tag: constraint values}) of the NLP `prob` at the primal `point`."""
    g, f = ca.Function("gf", [prob.w, prob.p], [prob.g, prob.f])(point, prob.p_value)
    g = np.asarray(g).ravel()
    return float(f), {tag: g[np.concatenate(rows)] for tag, rows in prob.row_groups.items()}


def test_the_explicit_form_writes_the_same_equations(translation):
    """At a point whose knots obey the position updates, the explicit form (v_next a stage
    variable, the next state its gap row) has the implicit form's dynamics, contact and
    clearance rows and objective, and its gap rows close; the forms differ in layout only."""
    cond = translation.condition("ipopt_with_ca")
    task = cond.task
    forms = {gaps: build(cond.formulation.model_copy(update={"gaps": gaps}), task.scene,
                         task.horizon, task.limits, arm_pushing.start_state(task),
                         np.array([0.8, 0.1]))
             for gaps in ("implicit", "explicit")}
    implicit, explicit = forms["implicit"], forms["explicit"]
    rng = np.random.default_rng(3)
    values = implicit.decode(rng.uniform(0.0, 0.5, implicit.w.shape[0]))
    x, h = values["x"], task.horizon.h
    x[:, 0] = arm_pushing.start_state(task)
    for k in range(task.horizon.n):                  # q_{k+1} = q_k + h v_{k+1}, arm and box
        x[0:6, k + 1] = x[0:6, k] + h * x[6:12, k + 1]
        x[12:14, k + 1] = x[12:14, k] + h * x[14:16, k + 1]
    v_next = np.r_[x[6:12, 1:], x[14:16, 1:]]
    points = {"implicit": implicit.encode(values),
              "explicit": explicit.encode({**values, "v_next": v_next})}
    out = {gaps: _objective_and_rows(prob, points[gaps]) for gaps, prob in forms.items()}
    assert out["explicit"][0] == pytest.approx(out["implicit"][0], rel=1e-12)
    rows_i, rows_e = out["implicit"][1], out["explicit"][1]
    assert set(rows_e) == set(rows_i) - {"arm_position", "box_position"} | {"gap"}
    for tag in set(rows_i) & set(rows_e):
        np.testing.assert_allclose(rows_e[tag], rows_i[tag], rtol=1e-10, atol=1e-10)
    assert np.abs(rows_i["arm_position"]).max() < 1e-12
    assert np.abs(rows_e["gap"]).max() < 1e-12


def test_the_lifted_tip_writes_the_same_equations(translation):
    """With tip_variables the NLP has the unlifted one's rows and objective at any point whose
    lifted tip is the arm's (p = FK(q), v_tip = J(q) v at every knot), its tip rows close
    there, and the trivial guess is such a point."""
    cond = translation.condition("ipopt_with_ca")
    task = cond.task
    start = arm_pushing.start_state(task)
    forms = {lift: build(cond.formulation.model_copy(update={"tip_variables": lift}),
                         task.scene, task.horizon, task.limits, start, np.array([0.8, 0.1]))
             for lift in (False, True)}
    plain, lifted = forms[False], forms[True]
    values = plain.decode(np.random.default_rng(4).uniform(0.0, 0.5, plain.w.shape[0]))
    q, v = values["x"][0:6, 1:], values["x"][6:12, 1:]
    kinematics = [geo.tip(task.scene, ca.DM(q[:, k])) for k in range(q.shape[1])]
    p_tip = np.hstack([np.asarray(pos) for pos, _ in kinematics])
    v_tip = np.hstack([np.asarray(jac @ v[:, k]) for k, (_, jac) in enumerate(kinematics)])
    points = {False: plain.encode(values),
              True: lifted.encode({**values, "p_tip": p_tip, "v_tip": v_tip})}
    out = {lift: _objective_and_rows(prob, points[lift]) for lift, prob in forms.items()}
    assert out[True][0] == pytest.approx(out[False][0], rel=1e-12)
    rows_plain, rows_lifted = out[False][1], out[True][1]
    assert set(rows_lifted) == set(rows_plain) | {"tip_position", "tip_velocity"}
    for tag in rows_plain:
        np.testing.assert_allclose(rows_lifted[tag], rows_plain[tag], rtol=1e-10, atol=1e-10)
    assert np.abs(np.r_[rows_lifted["tip_position"], rows_lifted["tip_velocity"]]).max() < 1e-12
    g0 = np.asarray(ca.Function("g", [lifted.w, lifted.p], [lifted.g])(
        lifted.w0, lifted.p_value)).ravel()
    tip_rows = np.concatenate(lifted.row_groups["tip_position"] +
                              lifted.row_groups["tip_velocity"])
    assert np.abs(g0[tip_rows]).max() < 1e-12


def test_the_slack_scale_multiplies_every_slack_weight(translation):
    """The objective at one point with slack_scale 0.01 and 1 differs by 0.99 times the
    weighted sum of the pair slacks (w2) and the friction law's slacks (its own weight)."""
    cond = translation.condition("ipopt_with_ca")
    task, form = cond.task, cond.formulation
    start, goal = arm_pushing.start_state(task), np.array([0.8, 0.1])
    problems = [build(form, task.scene, task.horizon, task.limits, start, goal, scale)
                for scale in (0.01, 1.0)]
    point = np.random.default_rng(5).uniform(0.0, 0.5, problems[0].w.shape[0])
    f = [float(ca.Function("f", [p.w, p.p], [p.f])(point, p.p_value)) for p in problems]
    values = problems[0].decode(point)
    slacks = form.slack_weight * sum(values[f"s_{c}"].sum() for c in range(4)) \
        + form.friction.slack_weight * values["slack"].sum()
    assert f[1] - f[0] == pytest.approx(0.99 * slacks, rel=1e-9)


def test_a_slack_homotopy_solves_at_each_factor_then_at_the_declared_weights(translation):
    cond = translation.condition("ipopt_with_ca_slack_homotopy")
    out = arm_pushing.run(cond, {"goal_x": 0.656, "goal_y": -0.038}, 120)
    assert out.metrics["solver_homotopy_solves"] == len(cond.formulation.slack_homotopy) + 1
    assert out.metrics["success"], out.metrics["failure_reason"]


def test_a_plan_whose_tip_enters_the_box_fails_on_penetration(translation):
    from types import SimpleNamespace
    task = translation.condition("ipopt_with_ca").task
    clean = {"box_final_error": 0.0, "box_final_speed": 0.0, "slack_max": 0.0,
             "complementarity_max": 0.0, "phantom_force_max_n": 0.0,
             "friction_violation_max_n": 0.0, "contact_cone_violation_max_n": 0.0,
             "penetration_max": 0.0}
    solved = SimpleNamespace(success=True, status="Solve_Succeeded")
    assert arm_pushing.judge(task, solved, clean) == []
    reasons = arm_pushing.judge(task, solved, {**clean, "penetration_max": 1.0})
    assert reasons == ["tip inside the box by 1.00e+00 of its half side > 1e-06"]


def test_a_translation_recording_holds_each_pairs_activation_trigger(translation, tmp_path):
    """n^T d per pair, by face: the -x face's inward normal is +x, so its trigger is the goal's
    x less the box's; the +x face's is the opposite."""
    from pipeline.recording import Verdict, read_series
    cond = translation.condition("ipopt_with_ca")
    x0, traj = free_motion(cond.task)
    traj.update(arm_pushing.knot_geometry(cond.task.scene, traj["q"], traj["v"], traj["q_box"],
                                          traj["v_box"]))
    n = cond.task.horizon.n
    goal = np.array([0.8, 0.1])
    traj.update(time_s=np.arange(n + 1) * cond.task.horizon.h, goal=goal,
                box_side_m=np.array(cond.task.scene.box.side_m),
                tip_radius_m=np.array(cond.task.scene.tip.radius_m), slack=np.zeros(n),
                friction_slack=np.zeros(4 * n))
    cond.task_kind.record(tmp_path / "plan.rrd", "test", traj,
                          Verdict(True, (), "Solve_Succeeded", {}, cond.task))
    _, trigger = read_series(tmp_path / "plan.rrd")["/series/trigger"]
    faces = [p.face for p in cond.task.scene.pairs]
    dx = goal[0] - traj["q_box"][0]
    np.testing.assert_allclose(trigger[:, faces.index("-x")], dx, atol=1e-6)
    np.testing.assert_allclose(trigger[:, faces.index("+x")], -dx, atol=1e-6)
