"""The UR3e arm: its model (`ur3e.urdf` beside this file, written from Universal Robots'
published numbers; sources in the file) and its rigid-body dynamics as CasADi SX functions with
exact derivatives, built by adam-robotics' CasADi backend from the same file.

Fixed base at `base_link` (z up), gravity 9.81 m/s^2 along -z (as Pinocchio and MuJoCo);
q, v, tau are the six joint positions (rad), velocities (rad/s) and torques (N m) in the
order of JOINTS. Frame positions are in the base frame (m); frame Jacobians map v to the
frame's linear and angular velocity expressed in the base frame (Pinocchio's
LOCAL_WORLD_ALIGNED), rows (vx, vy, vz, wx, wy, wz).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import casadi as ca
import numpy as np

URDF = Path(__file__).with_name("ur3e.urdf")
JOINTS = ("shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
          "wrist_2_joint", "wrist_3_joint")
GRAVITY = 9.81  # m/s^2; adam's default is 9.80665


@dataclass(frozen=True)
class ArmDynamics:
    """CasADi functions of the fixed-base arm: mass matrix M(q) (6, 6), bias forces
    h(q, v) = C(q, v) v + g(q) (6,), forward dynamics a(q, v, tau) = M^-1 (tau - h) and
    inverse dynamics tau(q, v, a) = M a + h."""

    mass_matrix: ca.Function
    bias_forces: ca.Function
    forward_dynamics: ca.Function
    inverse_dynamics: ca.Function


@lru_cache(maxsize=1)
def _computations():
    from adam.casadi import KinDynComputations
    from urdf_parser_py.xml_reflection import core

    report = core.on_error
    # the URDF's <mujoco> block is for MuJoCo; the URDF parser reports every unknown tag
    core.on_error = lambda message: None if 'Unknown tag "mujoco"' in message else report(message)
    try:
        return KinDynComputations(str(URDF), list(JOINTS),
                                  gravity=np.array([0.0, 0.0, -GRAVITY, 0.0, 0.0, 0.0]))
    finally:
        core.on_error = report


_BASE = (ca.SX.eye(4), ca.SX.zeros(6))  # fixed base: identity pose, at rest


@dataclass(frozen=True)
class JointLimits:
    """The URDF's limits per joint, in JOINTS order: position (rad), speed (rad/s), torque
    (N m)."""

    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    effort: np.ndarray


@lru_cache(maxsize=1)
def joint_limits() -> JointLimits:
    import xml.etree.ElementTree as ET
    joints = {j.get("name"): j.find("limit") for j in ET.parse(URDF).getroot().iter("joint")}
    table = np.array([[float(joints[n].get(k)) for k in ("lower", "upper", "velocity", "effort")]
                      for n in JOINTS])
    return JointLimits(*table.T)


@lru_cache(maxsize=1)
def dynamics() -> ArmDynamics:
    kd = _computations()
    q, v, tau, a = (ca.SX.sym(n, len(JOINTS)) for n in ("q", "v", "tau", "a"))
    m = kd.mass_matrix_fun()(_BASE[0], q)[6:, 6:]  # floating-base sized: joints last
    h = kd.bias_force_fun()(_BASE[0], q, _BASE[1], v)[6:]
    return ArmDynamics(
        mass_matrix=ca.Function("mass_matrix", [q], [m]),
        bias_forces=ca.Function("bias_forces", [q, v], [h]),
        forward_dynamics=ca.Function("forward_dynamics", [q, v, tau], [ca.solve(m, tau - h)]),
        inverse_dynamics=ca.Function("inverse_dynamics", [q, v, a], [m @ a + h]))


@lru_cache(maxsize=8)
def frame_kinematics(frame: str) -> tuple[ca.Function, ca.Function]:
    """(position(q) (3,), jacobian(q) (6, 6)) of `frame` (a link of the URDF, e.g. 'tool0')."""
    kd = _computations()
    q = ca.SX.sym("q", len(JOINTS))
    pose = kd.forward_kinematics_fun(frame)(_BASE[0], q)
    jac = kd.jacobian_fun(frame)(_BASE[0], q)[:, 6:]
    return (ca.Function(f"{frame}_position", [q], [pose[:3, 3]]),
            ca.Function(f"{frame}_jacobian", [q], [jac]))


@lru_cache(maxsize=8)
def tip_kinematics(offset_m: float) -> tuple[ca.Function, ca.Function]:
    """(position(q) (3,), linear-velocity Jacobian(q) (3, 6)) of the pusher tip's centre, a
    point `offset_m` metres from tool0 along tool0's z axis (out of the flange), base frame."""
    kd = _computations()
    q = ca.SX.sym("q", len(JOINTS))
    pose = kd.forward_kinematics_fun("tool0")(_BASE[0], q)
    tip = pose[:3, 3] + offset_m * pose[:3, 2]
    return (ca.Function("tip_position", [q], [tip]),
            ca.Function("tip_jacobian", [q], [ca.jacobian(tip, q)]))
