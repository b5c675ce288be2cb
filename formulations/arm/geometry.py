"""Geometry of the arm-and-box scene as CasADi expressions (scene frame, m): the tip and the
link frames of the arm on its base, the box's pose from its generalised coordinates, and each
contact pair's point, inward normal and tangent basis.

The box's coordinates q_box are (x, y) of its centre in the translation task and its angle
about z (rad) in the rotation task, where the centre stays at `box.start_xy_m`.
"""
from __future__ import annotations

from functools import lru_cache

import casadi as ca
import numpy as np

from formulations.arm.scene import ArmScene, ContactPair
from formulations.arm.ur3e import JOINTS, frame_kinematics, joint_limits, tip_kinematics

OUTWARD = {"-x": (-1.0, 0.0), "+x": (1.0, 0.0), "-y": (0.0, -1.0), "+y": (0.0, 1.0)}


def box_dofs(scene: ArmScene) -> int:
    return 2 if scene.motion == "translation" else 1


def _yaw(angle) -> ca.SX:
    c, s = ca.cos(angle), ca.sin(angle)
    return ca.vertcat(ca.horzcat(c, -s, 0), ca.horzcat(s, c, 0), ca.horzcat(0, 0, 1))


def base_pose(scene: ArmScene) -> tuple[np.ndarray, np.ndarray]:
    """(R (3, 3), t (3,)) of the robot's base frame in the scene frame."""
    yaw = scene.arm.base_yaw_rad
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]), np.array(scene.arm.base_xyz_m)


def tip(scene: ArmScene, q) -> tuple[ca.SX, ca.SX]:
    """(position (3,), linear-velocity Jacobian (3, 6)) of the tip's centre at q."""
    pos, jac = tip_kinematics(scene.tip.offset_m)
    r, t = base_pose(scene)
    return r @ pos(q) + t, r @ jac(q)


def frame_position(scene: ArmScene, frame: str, q) -> ca.SX:
    """The origin of a link frame of the URDF at q (3,)."""
    r, t = base_pose(scene)
    return r @ frame_kinematics(frame)[0](q) + t


def tool_axis(scene: ArmScene, q) -> ca.SX:
    """tool0's z axis at q (unit, scene frame): the direction from the flange to the tip."""
    r, _ = base_pose(scene)
    p0 = frame_kinematics("tool0")[0](q)
    p1 = tip_kinematics(1.0)[0](q)
    return r @ (p1 - p0)


def box_centre(scene: ArmScene, q_box) -> ca.SX:
    z = scene.table_height_m + 0.5 * scene.box.side_m
    if scene.motion == "translation":
        return ca.vertcat(q_box[0], q_box[1], z)
    return ca.DM([*scene.box.start_xy_m, z])


def box_angle(scene: ArmScene, q_box):
    return q_box[0] if scene.motion == "rotation" else 0.0


def box_point_velocity(scene: ArmScene, q_box, v_box, point) -> ca.SX:
    """Velocity (3,) of the box's material point at `point` (m/s)."""
    if scene.motion == "translation":
        return ca.vertcat(v_box[0], v_box[1], 0)
    arm = point - box_centre(scene, q_box)
    return ca.vertcat(-v_box[0] * arm[1], v_box[0] * arm[0], 0)


def pair_frame(scene: ArmScene, pair: ContactPair, q_box, p_tip=None
               ) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX]:
    """(point, inward normal n, horizontal tangent t1, vertical tangent t2 = +z), each (3,).
    n is the direction in which the face can push the box; t1 = z x n. For a pair with
    `extent: face` and the tip's centre `p_tip` given, the point is the point nearest it of
    the face's flat square (the face less its edge margin); without `p_tip`, the face's
    centre."""
    rot = _yaw(box_angle(scene, q_box))
    ox, oy = OUTWARD[pair.face]
    outward = rot @ ca.DM([ox, oy, 0.0])
    t1 = rot @ ca.DM([oy, -ox, 0.0])  # z x (-outward)
    t2 = ca.DM([0.0, 0.0, 1.0])
    half = 0.5 * scene.box.side_m
    centre = box_centre(scene, q_box) + half * outward
    if pair.extent == "face" and p_tip is not None:
        rel = p_tip - centre
        flat = half - pair.edge_margin_m
        lateral, vertical = (_smooth_clamp(ca.dot(rel, t), flat, pair.edge_smoothing_m)
                             for t in (t1, t2))
    else:
        lateral, vertical = pair.lateral_m, pair.vertical_m
    return centre + lateral * t1 + vertical * t2, -outward, t1, t2


def _smooth_clamp(x, half: float, eps: float):
    """x clamped to [-half, half], each corner rounded over eps: x minus the smooth excesses
    (y + sqrt(y^2 + eps^2)) / 2 of x - half and -x - half."""
    def excess(y):
        return 0.5 * (y + ca.sqrt(y * y + eps * eps))
    return x - excess(x - half) + excess(-x - half)


def pair_distance(scene: ArmScene, pair: ContactPair, p_tip, q_box) -> ca.SX:
    """phi (m): the distance from the tip sphere's surface, centred at `p_tip` (3,), to the
    pair's point (>= 0 when the sphere does not contain the point)."""
    d = p_tip - pair_frame(scene, pair, q_box, p_tip)[0]
    return ca.sqrt(ca.sumsqr(d) + 1e-12) - scene.tip.radius_m


def box_exterior(scene: ArmScene, p_tip, q_box, order: int = 8) -> ca.SX:
    """A smooth measure of the tip's centre `p_tip` (3,) outside the box grown by the tip
    radius: the `order`-norm of its offset from the box centre in the box frame over
    (side / 2 + radius), minus 1. Zero on the grown box's faces at their centres, >= 0
    outside the grown box; the norm rounds the corners inwards (a corner region of size
    ~ (2^(1/order) - 1) of the half side stays allowed)."""
    rot = _yaw(box_angle(scene, q_box))
    offset = rot.T @ (p_tip - box_centre(scene, q_box))
    scale = 0.5 * scene.box.side_m + scene.tip.radius_m
    return ca.sum1((offset / scale) ** order) ** (1.0 / order) - 1.0


def inverse_kinematics(scene: ArmScene, tip_xyz_m, tool_axis_dir, seed_q: np.ndarray
                       ) -> tuple[np.ndarray, float]:
    """(q, miss): the configuration within the joint limits nearest `seed_q` that puts the tip
    at `tip_xyz_m` with tool0's z axis as close as it gets to `tool_axis_dir` (None: free), by
    a small IPOPT solve from the seed; `miss` (m) is how far the tip stays from the target."""
    q = ca.SX.sym("q", len(JOINTS))
    cost = 1e-3 * ca.sumsqr(q - seed_q)
    if tool_axis_dir is not None:
        axis = np.asarray(tool_axis_dir, float)
        cost += 10.0 * ca.sumsqr(tool_axis(scene, q) - axis / np.linalg.norm(axis))
    nlp = {"x": q, "f": cost, "g": tip(scene, q)[0] - np.asarray(tip_xyz_m, float)}
    solver = ca.nlpsol("ik", "ipopt", nlp, {"ipopt.print_level": 0, "print_time": False,
                                            "ipopt.sb": "yes", "ipopt.tol": 1e-12})
    limits = joint_limits()
    sol = solver(x0=seed_q, lbx=limits.lower, ubx=limits.upper, lbg=0, ubg=0)
    return np.asarray(sol["x"]).ravel(), float(np.linalg.norm(np.asarray(sol["g"]).ravel()))


@lru_cache(maxsize=64)
def start_configuration(scene: ArmScene) -> np.ndarray:
    """The arm's start configuration (rad, read-only, solved once per scene): the tip at
    `arm.start.tip_xyz_m` exactly, tool0's z axis towards `arm.start.tool_axis`, q near
    `arm.start.seed_q_rad`. Raises ValueError naming the keys when the tip cannot be put
    there."""
    start = scene.arm.start
    q, miss = inverse_kinematics(scene, start.tip_xyz_m, start.tool_axis,
                                 np.asarray(start.seed_q_rad, float))
    if miss > 1e-6:
        raise ValueError(f"arm.start.tip_xyz_m {list(start.tip_xyz_m)} is out of the arm's reach "
                         f"from arm.base_xyz_m {list(scene.arm.base_xyz_m)} (the nearest tip "
                         f"position from arm.start.seed_q_rad misses it by {miss:.3f} m)")
    q.flags.writeable = False  # cached: one array for every caller
    return q


@lru_cache(maxsize=64)
def unreachable_pairs(scene: ArmScene) -> tuple[tuple[int, float], ...]:
    """The contact pairs whose point the tip cannot touch with the box at its start (the tip's
    centre one radius out along the face's outward normal): (index, miss in m), from the start
    configuration as the seed."""
    q0 = start_configuration(scene)
    q_box = ca.DM(list(scene.box.start_xy_m) if scene.motion == "translation" else [0.0])
    out = []
    for i, pair in enumerate(scene.pairs):
        point, normal, _, _ = pair_frame(scene, pair, q_box)
        dock = np.asarray(point - scene.tip.radius_m * normal).ravel()
        _, miss = inverse_kinematics(scene, dock, None, q0)
        if miss > 1e-6:
            out.append((i, miss))
    return tuple(out)


SKELETON = ("base_link", "shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link",
            "wrist_2_link", "wrist_3_link", "tool0")
"""The link frames whose origins, joined in order and then to the tip, draw the arm."""


@lru_cache(maxsize=64)
def knot_function(scene: ArmScene) -> ca.Function:
    """Numeric geometry of one knot: (q, v, q_box, v_box) -> tip (3,), skeleton (3, 9) (the
    SKELETON frames' origins, then the tip), and per pair (columns) phi (1, P), slip along
    (t1, t2) (2, P), point (3, P), inward normal (3, P), t1 (3, P); box exterior measure; per
    pair the separation speed n . (v_point - v_tip) (1, P, m/s: the box's point leaving the
    tip along the push)."""
    q, v = ca.SX.sym("q", len(JOINTS)), ca.SX.sym("v", len(JOINTS))
    q_box, v_box = ca.SX.sym("q_box", box_dofs(scene)), ca.SX.sym("v_box", box_dofs(scene))
    p_tip, j_tip = tip(scene, q)
    v_tip = j_tip @ v
    cols = {"phi": [], "slip": [], "point": [], "normal": [], "t1": []}
    separation = []
    for pair in scene.pairs:
        point, normal, t1, t2 = pair_frame(scene, pair, q_box, p_tip)
        rel = v_tip - box_point_velocity(scene, q_box, v_box, point)
        separation.append(-ca.dot(normal, rel))
        cols["phi"].append(pair_distance(scene, pair, p_tip, q_box))
        cols["slip"].append(ca.vertcat(ca.dot(t1, rel), ca.dot(t2, rel)))
        cols["point"].append(point)
        cols["normal"].append(normal)
        cols["t1"].append(t1)
    skeleton = ca.horzcat(*[frame_position(scene, f, q) for f in SKELETON], p_tip)
    outs = [p_tip, skeleton] + [ca.horzcat(*cols[k]) for k in cols] + [
        box_exterior(scene, p_tip, q_box), ca.horzcat(*separation)]
    return ca.Function("knot_geometry", [q, v, q_box, v_box], outs,
                       ["q", "v", "q_box", "v_box"],
                       ["tip", "skeleton", *cols, "exterior", "separation"])
