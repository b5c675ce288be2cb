"""The UR3e model: tool0 as the DH table says; Pinocchio and MuJoCo read the same masses and
dynamics from the one URDF; the CasADi dynamics and their exact derivatives equal Pinocchio's
crba / rnea / aba / frame Jacobians and their derivatives at random states."""
import casadi as ca
import mujoco
import numpy as np
import pinocchio as pin
import pytest

from formulations.arm.ur3e import (GRAVITY, JOINTS, URDF, dynamics, frame_kinematics,
                                   tip_kinematics)

DH = [(0.15185, 0.0, np.pi / 2), (0.0, -0.24355, 0.0), (0.0, -0.2132, 0.0),
      (0.13105, 0.0, np.pi / 2), (0.08535, 0.0, -np.pi / 2), (0.0921, 0.0, 0.0)]  # d, a, alpha
RNG = np.random.default_rng(20261216)
STATES = [(RNG.uniform(-np.pi, np.pi, 6), RNG.uniform(-2, 2, 6), RNG.uniform(-5, 5, 6))
          for _ in range(5)]


def dh_tool0(q):
    """tool0 in the DH base frame: the product of the standard DH transforms."""
    t = np.eye(4)
    for qi, (d, a, alpha) in zip(q, DH):
        ct, st, ca_, sa = np.cos(qi), np.sin(qi), np.cos(alpha), np.sin(alpha)
        t = t @ np.array([[ct, -st * ca_, st * sa, a * ct], [st, ct * ca_, -ct * sa, a * st],
                          [0, sa, ca_, d], [0, 0, 0, 1]])
    return t


@pytest.fixture(scope="module")
def pinocchio_model():
    model = pin.buildModelFromUrdf(str(URDF))
    model.gravity.linear = np.array([0.0, 0.0, -GRAVITY])
    assert [model.names[i] for i in range(1, model.njoints)] == list(JOINTS)
    return model, model.createData()


def test_tool0_is_where_the_dh_table_puts_it(pinocchio_model):
    model, data = pinocchio_model
    base, tool = model.getFrameId("base_link_inertia"), model.getFrameId("tool0")
    for q, _, _ in STATES:
        pin.framesForwardKinematics(model, data, q)
        in_dh_base = np.linalg.inv(data.oMf[base].homogeneous) @ data.oMf[tool].homogeneous
        np.testing.assert_allclose(in_dh_base, dh_tool0(q), atol=1e-12)


def test_pinocchio_and_mujoco_agree_on_masses_and_dynamics(pinocchio_model):
    model, data = pinocchio_model
    mj = mujoco.MjModel.from_xml_path(str(URDF))
    mj.opt.gravity[:] = [0.0, 0.0, -GRAVITY]
    md = mujoco.MjData(mj)
    for i in range(1, model.njoints):  # the body each joint moves
        body = mj.jnt_bodyid[mj.joint(model.names[i]).id]
        assert mj.body_mass[body] == pytest.approx(model.inertias[i].mass, rel=1e-12)
        np.testing.assert_allclose(mj.body_inertia[body],
                                   np.sort(np.linalg.eigvalsh(model.inertias[i].inertia))[::-1],
                                   rtol=1e-9)
    for q, v, _ in STATES:
        md.qpos[:], md.qvel[:] = q, v
        mujoco.mj_forward(mj, md)
        full = np.zeros((6, 6))
        mujoco.mj_fullM(mj, md, full)
        np.testing.assert_allclose(full, pin.crba(model, data, q), atol=1e-12)
        np.testing.assert_allclose(md.qfrc_bias, pin.rnea(model, data, q, v, np.zeros(6)),
                                   atol=1e-11)


def test_casadi_dynamics_equal_pinocchio_with_their_derivatives(pinocchio_model):
    model, data = pinocchio_model
    dyn = dynamics()
    q, v, tau = (ca.SX.sym(n, 6) for n in ("q", "v", "tau"))
    rnea_d = ca.Function("d", [q, v, tau], [ca.jacobian(dyn.inverse_dynamics(q, v, tau), q),
                                            ca.jacobian(dyn.inverse_dynamics(q, v, tau), v)])
    aba_d = ca.Function("d", [q, v, tau], [ca.jacobian(dyn.forward_dynamics(q, v, tau), q),
                                           ca.jacobian(dyn.forward_dynamics(q, v, tau), v),
                                           ca.jacobian(dyn.forward_dynamics(q, v, tau), tau)])
    for qn, vn, tn in STATES:
        m = pin.crba(model, data, qn)
        m = np.triu(m) + np.triu(m, 1).T
        np.testing.assert_allclose(dyn.mass_matrix(qn), m, atol=1e-9)
        np.testing.assert_allclose(np.asarray(dyn.bias_forces(qn, vn)).ravel(),
                                   pin.rnea(model, data, qn, vn, np.zeros(6)), atol=1e-9)
        np.testing.assert_allclose(np.asarray(dyn.forward_dynamics(qn, vn, tn)).ravel(),
                                   pin.aba(model, data, qn, vn, tn), atol=1e-9)
        np.testing.assert_allclose(np.asarray(dyn.inverse_dynamics(qn, vn, tn)).ravel(),
                                   pin.rnea(model, data, qn, vn, tn), atol=1e-9)
        drdq, drdv, _ = pin.computeRNEADerivatives(model, data, qn, vn, tn)
        dq, dv = rnea_d(qn, vn, tn)
        np.testing.assert_allclose(dq, drdq, atol=1e-9)
        np.testing.assert_allclose(dv, drdv, atol=1e-9)
        dadq, dadv, dadtau = pin.computeABADerivatives(model, data, qn, vn, tn)
        dq, dv, dt = aba_d(qn, vn, tn)
        scale = max(1.0, np.abs(dadq).max())  # forward dynamics derivatives reach ~1e4
        np.testing.assert_allclose(np.asarray(dq) / scale, dadq / scale, atol=1e-9)
        np.testing.assert_allclose(np.asarray(dv) / scale, dadv / scale, atol=1e-9)
        np.testing.assert_allclose(np.asarray(dt) / scale, dadtau / scale, atol=1e-9)


@pytest.mark.parametrize("frame", ["tool0", "wrist_3_link", "forearm_link"])
def test_frame_position_and_jacobian_equal_pinocchio(pinocchio_model, frame):
    model, data = pinocchio_model
    position, jacobian = frame_kinematics(frame)
    fid = model.getFrameId(frame)
    q = ca.SX.sym("q", 6)
    d_position = ca.Function("d", [q], [ca.jacobian(position(q), q)])
    for qn, _, _ in STATES:
        pin.computeJointJacobians(model, data, qn)
        pin.updateFramePlacements(model, data)
        jac = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose(np.asarray(position(qn)).ravel(), data.oMf[fid].translation, atol=1e-12)
        np.testing.assert_allclose(jacobian(qn), jac, atol=1e-9)
        np.testing.assert_allclose(d_position(qn), jac[:3], atol=1e-9)  # exact derivative


def test_tip_position_and_jacobian_equal_pinocchio_for_a_frame_at_the_offset(pinocchio_model):
    model, _ = pinocchio_model
    model = model.copy()
    tool = model.frames[model.getFrameId("tool0")]
    offset = 0.05
    model.addFrame(pin.Frame("tip", tool.parentJoint, model.getFrameId("tool0"),
                             tool.placement * pin.SE3(np.eye(3), np.array([0.0, 0.0, offset])),
                             pin.FrameType.OP_FRAME))
    data = model.createData()
    fid = model.getFrameId("tip")
    position, jacobian = tip_kinematics(offset)
    for qn, _, _ in STATES:
        pin.computeJointJacobians(model, data, qn)
        pin.updateFramePlacements(model, data)
        np.testing.assert_allclose(np.asarray(position(qn)).ravel(), data.oMf[fid].translation, atol=1e-12)
        np.testing.assert_allclose(jacobian(qn), pin.getFrameJacobian(
            model, data, fid, pin.LOCAL_WORLD_ALIGNED)[:3], atol=1e-9)
