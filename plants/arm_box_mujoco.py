"""The MuJoCo replay of an arm pushing plan (`replay: {kind: mujoco_arm}`): the project's UR3e
description on its base, the pusher tip on tool0, the box on the table, the arm's joints
driven by torque motors under a joint-space PD law with the plan's torques as feed-forward.

The planner never sees this model. The tip sphere is the only part of the arm that collides,
and only with the box (robot-box friction); the box's degrees of freedom are the plan's
(`box_joints: planned`: slide x, y and a free vertical slide so it rests on the table with
box-ground friction in translation; a frictionless vertical hinge through its centre in
rotation) or a free body (`free`, the extra that shows what the planar assumption hides).

Per control interval the plant holds a joint command: the position and velocity setpoints
move linearly from the last command's to the new one over the interval, and the motor torque
is tau_ff + kp (q_ref - q) + kd (v_ref - v), clipped to the URDF's effort limits, at every
simulation step. The failure decomposition (pipeline.tasks.arm_execution) also drives it in
ways that each remove one cause: the arm's joints set along a path at every simulation step
(`follow`), and, in a model built without the tip's contact, the box under a given wrench
(`push`) or released from a given state (`set_box`).
"""
from __future__ import annotations

import importlib.util
from typing import Literal

import numpy as np
from pydantic import Field

from formulations.arm.geometry import base_pose, box_dofs
from formulations.arm.scene import ArmScene
from formulations.arm.ur3e import JOINTS, URDF, joint_limits
from common.schema import Strict
from plants.registry import PLANTS, PlantKind


class ServojParams(Strict):
    """A UR controller's servoj(q, t, lookahead_time, gain), as URScript documents it: a joint
    position target every `period_s` (t; 0.002 s is the controller's 500 Hz), `lookahead_time_s`
    in [0.03, 0.2] s and `gain` in [100, 2000], at their URScript defaults. UR does not publish
    the servo law; modelled as the joint acceleration gain (q_target - (q + lookahead v)),
    the current position projected forward by the lookahead, realised by the joint servo
    exactly (torque M a + bias, clipped to the effort limits): with the defaults a PD law of
    17 rad/s at a damping ratio of 0.87 on every joint."""

    period_s: float = Field(0.002, gt=0)
    lookahead_time_s: float = Field(0.1, ge=0.03, le=0.2)
    gain: float = Field(300.0, ge=100, le=2000)


class ArmReplayParams(Strict):
    """Simulation step (s); the PD law's bandwidth (rad/s) and damping ratio, which set each
    joint's gains from its own inertia at the start configuration (kp = M_ii w^2,
    kd = 2 zeta M_ii w: the wrist's inertia is ~1e-4 of the shoulder's, so one gain for all
    would be unstable or slack); the box's joints; contact solref (time constant s, damping
    ratio) and solimp as MuJoCo defines them; friction cone."""

    kind: Literal["mujoco_arm"] = "mujoco_arm"
    timestep_s: float = Field(5e-4, gt=0)
    bandwidth_rad_s: float = Field(60.0, gt=0)
    damping_ratio: float = Field(1.0, gt=0)
    box_joints: Literal["planned", "free"] = "planned"
    drive: Literal["pd", "servoj"] = Field("pd", description=(
        "'pd': the joint PD law with the plan's torques as feed-forward; 'servoj': joint "
        "position targets as a UR controller's servoj takes them (`servoj`), no feed-forward"))
    servoj: ServojParams = ServojParams()
    solref: tuple[float, float] = (0.002, 1.0)
    solimp: tuple[float, float, float, float, float] = (0.95, 0.99, 0.001, 0.5, 2.0)
    cone: Literal["elliptic", "pyramidal"] = "elliptic"


def build_model(scene: ArmScene, cfg: ArmReplayParams, tip_contact: bool = True):
    """The MjModel of the scene: the arm from the URDF, tip, table and box; without
    `tip_contact` the tip does not touch the box (the box moves only as it is pushed by an
    applied wrench or as it is set)."""
    import mujoco
    spec = mujoco.MjSpec.from_file(str(URDF))
    spec.option.timestep = cfg.timestep_s
    spec.option.gravity = [0.0, 0.0, -scene.gravity_mps2]
    spec.option.cone = (mujoco.mjtCone.mjCONE_ELLIPTIC if cfg.cone == "elliptic"
                        else mujoco.mjtCone.mjCONE_PYRAMIDAL)
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    for geom in spec.geoms:  # the links' own shapes do not collide
        geom.contype, geom.conaffinity = 0, 0
    _, pos = base_pose(scene)
    base = spec.body("base_link")
    base.pos = pos
    base.quat = [np.cos(scene.arm.base_yaw_rad / 2), 0.0, 0.0, np.sin(scene.arm.base_yaw_rad / 2)]
    spec.body("tool0").add_geom(name="tip", type=mujoco.mjtGeom.mjGEOM_SPHERE,
                                size=[scene.tip.radius_m, 0, 0], pos=[0, 0, scene.tip.offset_m],
                                mass=0.0, contype=0, conaffinity=0)
    half = 0.5 * scene.box.side_m
    rotation = scene.motion == "rotation"
    spec.worldbody.add_geom(name="table", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[5, 5, 0.1],
                            pos=[0, 0, scene.table_height_m], contype=0, conaffinity=0)
    box = spec.worldbody.add_body(name="box", pos=[*scene.box.start_xy_m,
                                                   scene.table_height_m + half])
    if cfg.box_joints == "free":
        box.add_freejoint(name="box")
    elif rotation:
        box.add_joint(name="box_angle", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1])
    else:
        for axis, name in (([1, 0, 0], "box_x"), ([0, 1, 0], "box_y"), ([0, 0, 1], "box_z")):
            box.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=axis)
    box.add_geom(name="box", type=mujoco.mjtGeom.mjGEOM_BOX, size=[half] * 3,
                 mass=scene.box.mass_kg, contype=0, conaffinity=0)
    # the only contacts, each with its own friction (MuJoCo would take the larger of two
    # geoms' coefficients): tip-box, and box-table unless the box turns on its joint
    pairs = [("tip", "box", scene.box.mu_robot)] if tip_contact else []
    if not (rotation and cfg.box_joints == "planned"):
        pairs.append(("box", "table", scene.box.mu_ground))
    for g1, g2, mu in pairs:
        pair = spec.add_pair(geomname1=g1, geomname2=g2)
        pair.condim, pair.friction = 3, [mu, mu, 0.0, 0.0, 0.0]
        pair.solref, pair.solimp = list(cfg.solref), list(cfg.solimp)
    effort = joint_limits().effort
    for name, limit in zip(JOINTS, effort):
        spec.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT,
                          ctrlrange=[-limit, limit], ctrllimited=True)
    return spec.compile()


class ArmBoxPlant:
    """The arm and the box in MuJoCo, under the joint PD law (see the module's docstring),
    its gains set at each reset.
    State: [q (6), v (6), q_box, v_box] with q_box as the plan's (x, y in m or the angle in
    rad), read from the simulation whatever its box joints."""

    def __init__(self, scene: ArmScene, cfg: ArmReplayParams, tip_contact: bool = True) -> None:
        import mujoco
        self._mj = mujoco
        self.scene, self.cfg = scene, cfg
        self.model = build_model(scene, cfg, tip_contact)
        self.data = mujoco.MjData(self.model)
        self._arm_q = np.array([self.model.joint(n).qposadr[0] for n in JOINTS])
        self._arm_v = np.array([self.model.joint(n).dofadr[0] for n in JOINTS])
        self._box_joint = self.model.joint("box" if cfg.box_joints == "free" else
                                           ("box_angle" if scene.motion == "rotation" else "box_x"))
        self._box_body = self.model.body("box").id
        # -1 where the compiler dropped the geom (no pair names it: a model without the tip's
        # contact)
        self._tip_geom, self._box_geom = (mujoco.mj_name2id(
            self.model, mujoco.mjtObj.mjOBJ_GEOM, name) for name in ("tip", "box"))
        self._impulse = np.zeros(3)
        self._kp = self._kd = np.zeros(6)
        self._setpoint = (np.zeros(6), np.zeros(6))
        self.time_s = 0.0

    def reset(self, state: np.ndarray) -> None:
        """The arm at q, v of `state` with the box at rest where the scene puts it (the plan's
        start)."""
        self._mj.mj_resetData(self.model, self.data)
        self.data.qpos[self._arm_q] = state[:6]
        self.data.qvel[self._arm_v] = state[6:12]
        self._mj.mj_forward(self.model, self.data)
        mass = np.zeros((self.model.nv, self.model.nv))
        self._mj.mj_fullM(self.model, self.data, mass)
        inertia = mass[self._arm_v, self._arm_v]  # the diagonal entries
        w = self.cfg.bandwidth_rad_s
        self._kp, self._kd = inertia * w * w, 2.0 * self.cfg.damping_ratio * inertia * w
        self._setpoint = (state[:6].copy(), state[6:12].copy())
        self.time_s = 0.0

    def track(self, q_ref: np.ndarray, v_ref: np.ndarray, tau_ff: np.ndarray,
              duration_s: float) -> None:
        """Move the position setpoint linearly to `q_ref` over `duration_s` at the velocity
        setpoint `v_ref` (a backward Euler step's velocity holds over the step), with
        feed-forward `tau_ff` (N m) held."""
        steps = max(int(round(duration_s / self.model.opt.timestep)), 1)
        q0, limit = self._setpoint[0], joint_limits().effort
        if self.cfg.drive == "servoj":
            self._servoj(q0, np.asarray(q_ref, float), steps)
            self._setpoint = (np.array(q_ref, float), np.array(v_ref, float))
            self.time_s += steps * self.model.opt.timestep
            return
        for i in range(1, steps + 1):
            s = i / steps
            q_set, v_set = (1 - s) * q0 + s * q_ref, v_ref
            err_q = q_set - self.data.qpos[self._arm_q]
            err_v = v_set - self.data.qvel[self._arm_v]
            self.data.ctrl[:] = np.clip(tau_ff + self._kp * err_q + self._kd * err_v,
                                        -limit, limit)
            self._mj.mj_step(self.model, self.data)
            self._measure()
        self._setpoint = (np.array(q_ref, float), np.array(v_ref, float))
        self.time_s += steps * self.model.opt.timestep

    def _servoj(self, q0: np.ndarray, q_ref: np.ndarray, steps: int) -> None:
        """`steps` simulation steps under servoj (ServojParams): the target moves linearly
        from `q0` to `q_ref` over the interval, and each servoj period sends the point its end
        should reach."""
        sj, dt = self.cfg.servoj, self.model.opt.timestep
        limit, duration = joint_limits().effort, steps * dt
        mass = np.zeros((self.model.nv, self.model.nv))
        arm = np.ix_(self._arm_v, self._arm_v)
        for i in range(steps):
            tick = np.floor(i * dt / sj.period_s + 1e-9) * sj.period_s
            s = min((tick + sj.period_s) / duration, 1.0)
            target = (1 - s) * q0 + s * q_ref
            q, v = self.data.qpos[self._arm_q], self.data.qvel[self._arm_v]
            accel = sj.gain * (target - (q + sj.lookahead_time_s * v))
            self._mj.mj_step1(self.model, self.data)   # M and the bias at this state
            self._mj.mj_fullM(self.model, self.data, mass)
            tau = mass[arm] @ accel + self.data.qfrc_bias[self._arm_v]
            self.data.ctrl[:] = np.clip(tau, -limit, limit)
            self._mj.mj_step2(self.model, self.data)
            self._measure()

    def follow(self, q_ref: np.ndarray, v_ref: np.ndarray, duration_s: float) -> None:
        """The arm's joints set, at every simulation step, on the line from the last setpoint
        to `q_ref` (rad) at the velocity `v_ref` (rad/s) over `duration_s`: a kinematic arm,
        whose tip pushes the box with no tracking error."""
        steps = max(int(round(duration_s / self.model.opt.timestep)), 1)
        q0 = self._setpoint[0]
        self.data.ctrl[:] = 0.0
        for i in range(steps):
            s = i / steps
            self.data.qpos[self._arm_q] = (1 - s) * q0 + s * np.asarray(q_ref, float)
            self.data.qvel[self._arm_v] = v_ref
            self._mj.mj_step(self.model, self.data)
            self._measure()
        self.data.qpos[self._arm_q], self.data.qvel[self._arm_v] = q_ref, v_ref
        self._mj.mj_forward(self.model, self.data)
        self._setpoint = (np.array(q_ref, float), np.array(v_ref, float))
        self.time_s += steps * self.model.opt.timestep

    def push(self, force_n: np.ndarray, torque_nm: np.ndarray, duration_s: float) -> None:
        """The box under the wrench `force_n` (3,), `torque_nm` (3,) at its centre (world
        frame), held for `duration_s`, the arm held at its setpoint (meant for a model without
        the tip's contact)."""
        steps = max(int(round(duration_s / self.model.opt.timestep)), 1)
        self.data.xfrc_applied[self._box_body] = np.r_[force_n, torque_nm]
        self.data.ctrl[:] = 0.0
        for _ in range(steps):
            self.data.qpos[self._arm_q], self.data.qvel[self._arm_v] = self._setpoint
            self._mj.mj_step(self.model, self.data)
        self.data.xfrc_applied[self._box_body] = 0.0
        self.time_s += steps * self.model.opt.timestep

    def set_box(self, q_box: np.ndarray, v_box: np.ndarray) -> None:
        """The box at the plan's coordinates `q_box` (x, y in m or the angle in rad) moving at
        `v_box`, on its planned joints."""
        if self.cfg.box_joints == "free":
            raise ValueError("set_box needs box_joints: planned")
        j, n = self._box_joint, box_dofs(self.scene)
        start = np.array(self.scene.box.start_xy_m) if n == 2 else 0.0
        self.data.qpos[j.qposadr[0]:j.qposadr[0] + n] = np.asarray(q_box, float) - start
        self.data.qvel[j.dofadr[0]:j.dofadr[0] + n] = v_box
        self._mj.mj_forward(self.model, self.data)

    def tip_force(self) -> np.ndarray:
        """The force of the tip on the box now (3,, N, world frame), from MuJoCo's contacts."""
        total, f6 = np.zeros(3), np.zeros(6)
        if self._tip_geom < 0:
            return total
        for i in range(self.data.ncon):
            c = self.data.contact[i]
            pair = (c.geom1, c.geom2)
            if pair not in ((self._tip_geom, self._box_geom), (self._box_geom, self._tip_geom)):
                continue
            self._mj.mj_contactForce(self.model, self.data, i, f6)
            world = c.frame.reshape(3, 3).T @ f6[:3]   # on geom2, along geom1 -> geom2
            total += world if c.geom2 == self._box_geom else -world
        return total

    def _measure(self) -> None:
        """Add the simulation step's share of the tip's impulse on the box."""
        self._impulse += self.model.opt.timestep * self.tip_force()

    def take_impulse(self) -> np.ndarray:
        """The tip's impulse on the box (3,, N s, world frame) since the last call."""
        out, self._impulse = self._impulse, np.zeros(3)
        return out

    def state(self) -> np.ndarray:
        d, j = self.data, self._box_joint
        if self.cfg.box_joints == "free":
            pos, quat = d.qpos[j.qposadr[0]:j.qposadr[0] + 3], d.qpos[j.qposadr[0] + 3:j.qposadr[0] + 7]
            lin, ang = d.qvel[j.dofadr[0]:j.dofadr[0] + 3], d.qvel[j.dofadr[0] + 3:j.dofadr[0] + 6]
            yaw = 2 * np.arctan2(quat[3], quat[0])  # about z, for a box that stays upright
            q_box, v_box = ((pos[:2], lin[:2]) if self.scene.motion == "translation"
                            else (np.array([yaw]), ang[2:3]))
        else:
            n = box_dofs(self.scene)
            q_box = d.qpos[j.qposadr[0]:j.qposadr[0] + n] + (
                np.array(self.scene.box.start_xy_m) if n == 2 else 0.0)
            v_box = d.qvel[j.dofadr[0]:j.dofadr[0] + n]
        return np.r_[d.qpos[self._arm_q], d.qvel[self._arm_v], q_box, v_box]

    def box_pose(self) -> tuple[np.ndarray, float, float]:
        """The box's centre (3,), yaw (rad) and tilt (rad, the angle of its z axis from
        vertical)."""
        body = self.data.body("box")
        mat = body.xmat.reshape(3, 3)
        return body.xpos.copy(), float(np.arctan2(mat[1, 0], mat[0, 0])), \
            float(np.arccos(np.clip(mat[2, 2], -1.0, 1.0)))

    def describe(self) -> dict[str, float]:
        return {"replay_timestep_s": float(self.model.opt.timestep)}


def _availability() -> str | None:
    return None if importlib.util.find_spec("mujoco") else "the package mujoco is not installed"


def make(cfg: ArmReplayParams, scene: ArmScene, x0: np.ndarray) -> ArmBoxPlant:
    plant = ArmBoxPlant(scene, cfg)
    plant.reset(x0)
    return plant


PLANTS.register(PlantKind(name="mujoco_arm", config=ArmReplayParams, world="arm_box",
                          make=make, availability=_availability))
