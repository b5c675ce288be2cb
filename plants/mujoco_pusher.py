"""A MuJoCo plant for the pusher-slider (`plant: {kind: mujoco}`): a box sliding on a table,
pushed by a round pusher.

The controller never sees this model. The box (side a, height `slider_height_m`, mass m) rests
on an n x n grid of small spheres under its base, so the support pressure is close to uniform
(a bare box on a plane touches at its corners and has a larger limit-surface ratio c). The
pusher is a vertical cylinder on two world-frame slide joints, driven by velocity actuators
(gain `pusher_gain` N s/m, integrated implicitly), so it follows the commanded world-frame
velocity. Collision groups keep the box's sides for the pusher and its support spheres for
the table.

Measured state, as the controller's model defines it: [x, y, theta, py] with py the pusher
centre's coordinate along the pushed face (slider frame, m). Every contact parameter comes from
the experiment YAML (`MujocoPlantParams`).
"""
from __future__ import annotations

import importlib.util
import math
from functools import lru_cache
from typing import Literal

import numpy as np
from pydantic import Field

from formulations.pusher_slider.model import (GRAVITY, SEPARATE, SLIDE_LEFT, SLIDE_RIGHT, STICK,
                                              SliderParams)
from common.schema import Strict
from plants.base import SimulatedPlant
from plants.registry import PLANTS, PlantKind


class MujocoPlantParams(Strict):
    """MuJoCo contact and actuation parameters: step (s), n x n support spheres of radius (m),
    box height (m), pusher radius (m), velocity-actuator gain (N s/m) and mass (kg), contact
    solref (time constant s, damping ratio) and solimp as MuJoCo defines them, friction cone,
    and the slip speed (m/s) above which the pusher's motion along the face reads as sliding."""

    kind: Literal["mujoco"] = "mujoco"
    timestep_s: float = Field(0.001, gt=0)
    support_grid: int = Field(5, ge=2)
    support_radius_m: float = Field(0.002, gt=0)
    slider_height_m: float = Field(0.05, gt=0)
    pusher_radius_m: float = Field(0.005, gt=0)
    pusher_gain: float = Field(2000.0, gt=0)
    pusher_mass_kg: float = Field(0.5, gt=0)
    solref: tuple[float, float] = (0.005, 1.0)
    solimp: tuple[float, float, float] = (0.95, 0.99, 0.001)
    cone: Literal["elliptic", "pyramidal"] = "elliptic"
    slip_threshold_mps: float = Field(2e-3, gt=0)


def scene_xml(p: SliderParams, m: MujocoPlantParams) -> str:
    """MJCF of the table, the box on its support grid and the velocity-driven pusher."""
    half, hh = 0.5 * p.side, 0.5 * m.slider_height_m
    r = m.support_radius_m
    offsets = np.linspace(-half + r, half - r, m.support_grid)
    sref = f'solref="{m.solref[0]} {m.solref[1]}" solimp="{" ".join(map(str, m.solimp))}"'
    spheres = "\n".join(
        f'<geom type="sphere" size="{r}" pos="{x:.6f} {y:.6f} {-hh:.6f}" mass="0" '
        f'contype="1" conaffinity="1" condim="3" friction="{p.mu_ground} 0 0" {sref}/>'
        for x in offsets for y in offsets)
    return f"""<mujoco model="pusher_slider">
  <option timestep="{m.timestep_s}" gravity="0 0 {-GRAVITY}" integrator="implicitfast"
          cone="{m.cone}"/>
  <worldbody>
    <geom name="table" type="plane" size="5 5 0.1" contype="1" conaffinity="1"
          friction="{p.mu_ground} 0 0" {sref}/>
    <body name="slider" pos="0 0 {hh + r}">
      <freejoint name="slider"/>
      <geom name="slider_box" type="box" size="{half} {half} {hh}" mass="{p.mass}"
            contype="2" conaffinity="2" condim="3" friction="{p.mu_pusher} 0 0" {sref}/>
      {spheres}
    </body>
    <body name="pusher" pos="0 0 {hh + r}">
      <joint name="pusher_x" type="slide" axis="1 0 0"/>
      <joint name="pusher_y" type="slide" axis="0 1 0"/>
      <geom name="pusher" type="cylinder" size="{m.pusher_radius_m} {0.5 * hh}"
            mass="{m.pusher_mass_kg}" contype="2" conaffinity="2" condim="3"
            friction="{p.mu_pusher} 0 0" {sref}/>
    </body>
  </worldbody>
  <actuator>
    <velocity name="vx" joint="pusher_x" kv="{m.pusher_gain}" ctrlrange="-1 1"/>
    <velocity name="vy" joint="pusher_y" kv="{m.pusher_gain}" ctrlrange="-1 1"/>
  </actuator>
</mujoco>"""


class MujocoPushingPlant(SimulatedPlant):
    """MuJoCo pusher-slider driven by world-frame pusher velocities held over a step."""

    def __init__(self, params: SliderParams, mparams: MujocoPlantParams, x0: np.ndarray):
        super().__init__()
        import mujoco
        self._mj = mujoco
        self.params, self.mparams = params, mparams
        self.model = mujoco.MjModel.from_xml_string(scene_xml(params, mparams))
        self.data = mujoco.MjData(self.model)
        self._box = self.model.geom("slider_box").id
        self._pusher = self.model.geom("pusher").id
        self._slider_q = self.model.joint("slider").qposadr[0]
        self._pusher_q = self.model.joint("pusher_x").qposadr[0]
        self._z0 = float(self.data.qpos[self._slider_q + 2])
        self._reset(np.asarray(x0, float))

    def _reset(self, x: np.ndarray) -> None:
        """Place the box at pose (x, y, theta) and the pusher touching the face at py, at rest."""
        self._mj.mj_resetData(self.model, self.data)
        q = self.data.qpos
        q[self._slider_q:self._slider_q + 3] = [x[0], x[1], self._z0]
        q[self._slider_q + 3:self._slider_q + 7] = [math.cos(x[2] / 2), 0, 0, math.sin(x[2] / 2)]
        c, s = math.cos(x[2]), math.sin(x[2])
        bx = -0.5 * self.params.side - self.mparams.pusher_radius_m  # pusher centre, slider frame
        q[self._pusher_q] = x[0] + c * bx - s * x[3]
        q[self._pusher_q + 1] = x[1] + s * bx + c * x[3]
        self._mj.mj_forward(self.model, self.data)
        self._theta = float(x[2])

    @property
    def state(self) -> np.ndarray:
        """[x, y, theta, py] (m, m, rad, m): the box pose and the pusher's face coordinate.
        theta is continuous (unwrapped from the last reading), as the references' heading is."""
        q = self.data.qpos
        x, y = q[self._slider_q], q[self._slider_q + 1]
        w, qz = q[self._slider_q + 3], q[self._slider_q + 6]
        wrapped = 2.0 * math.atan2(qz, w)
        turn = wrapped - self._theta
        self._theta += math.atan2(math.sin(turn), math.cos(turn))
        dx, dy = q[self._pusher_q] - x, q[self._pusher_q + 1] - y
        py = -math.sin(wrapped) * dx + math.cos(wrapped) * dy
        return np.array([x, y, self._theta, py])

    def block_pose(self) -> np.ndarray:
        """[x, y, theta] (m, m, rad; world frame) of the box, theta continuous."""
        return self.state[:3]

    def pusher_xy(self) -> np.ndarray:
        """The pusher centre's position (m, world frame)."""
        return self.data.qpos[self._pusher_q:self._pusher_q + 2].copy()

    def place_pusher(self, xy: np.ndarray) -> None:
        """Put the pusher at rest at `xy` (m, world frame), the box where it is."""
        self.data.qpos[self._pusher_q:self._pusher_q + 2] = xy
        self.data.qvel[self.model.joint("pusher_x").dofadr[0]:][:2] = 0.0
        self._mj.mj_forward(self.model, self.data)

    def apply_impulse(self, point_xy: np.ndarray, impulse_xy: np.ndarray) -> None:
        """An impulse (N s, world frame, horizontal) on the box at `point_xy` (m, world frame,
        at the box's mid-height): its velocity jumps as rigid-body dynamics says."""
        body = self.model.body("slider").id
        jac_p, jac_r = np.zeros((3, self.model.nv)), np.zeros((3, self.model.nv))
        point = np.r_[point_xy, self.data.xpos[body][2]]
        self._mj.mj_jac(self.model, self.data, jac_p, jac_r, point, body)
        impulse = np.r_[impulse_xy, 0.0]
        m_inv_jt = np.zeros(self.model.nv)
        self._mj.mj_solveM(self.model, self.data, m_inv_jt.reshape(1, -1),
                           (jac_p.T @ impulse).reshape(1, -1))
        self.data.qvel[:] += m_inv_jt
        self._mj.mj_forward(self.model, self.data)

    def describe(self) -> dict[str, float]:
        """Figures of this plant for the trial's row: its measured limit-surface ratio c (m)."""
        return {"plant_limit_surface_c_m": measure_limit_surface(self.params, self.mparams)["c"]}

    def touching(self) -> bool:
        """Whether the pusher is in contact with the box now."""
        con = self.data.contact[:self.data.ncon]
        pair = {self._box, self._pusher}
        return any({int(g1), int(g2)} == pair for g1, g2 in zip(con.geom1, con.geom2))

    def _state(self) -> np.ndarray:
        return self.state

    def _step(self, v_world: np.ndarray, duration: float) -> tuple[np.ndarray, int]:
        """Hold the pusher velocity (m/s) for `duration` s; the state after and the mode taken:
        separate if the pusher touched the box for under half the step, else read from the mean
        slip along the face with `slip_threshold_mps`."""
        self.data.ctrl[:] = v_world
        n = max(1, round(duration / self.model.opt.timestep))
        py0 = self.state[3]
        touching = 0
        for _ in range(n):
            self._mj.mj_step(self.model, self.data)
            touching += self.touching()
        x = self.state
        if touching < 0.5 * n:
            return x, SEPARATE
        slip = (x[3] - py0) / (n * self.model.opt.timestep)
        thr = self.mparams.slip_threshold_mps
        return x, SLIDE_LEFT if slip > thr else SLIDE_RIGHT if slip < -thr else STICK


@lru_cache(maxsize=8)
def measure_limit_surface(params: SliderParams, mparams: MujocoPlantParams,
                          duration_s: float = 0.3) -> dict[str, float]:
    """The support's friction force f_max (N), moment m_max (N m) and c = m_max / f_max (m),
    measured by sliding the box alone: once pulled by a force of 2 f_max (model value) along x,
    once turned by a moment of 2 m_max, each friction read as applied load minus inertial load
    over the second half of the motion."""
    import mujoco
    model = mujoco.MjModel.from_xml_string(scene_xml(params, mparams))
    body = model.body("slider").id
    out = {}
    for name, axis, load in (("f_max", 0, 2 * params.f_max), ("m_max", 5, 2 * params.m_max)):
        data = mujoco.MjData(model)
        data.qpos[model.joint("pusher_x").qposadr[0]] = 1.0  # out of the way
        mujoco.mj_forward(model, data)
        n = round(duration_s / model.opt.timestep)
        for _ in range(n // 4):  # settle on the support
            mujoco.mj_step(model, data)
        data.xfrc_applied[body, axis] = load  # world-frame force x (0) or moment z (5)
        vel = []
        for _ in range(n):
            mujoco.mj_step(model, data)
            vel.append(data.qvel[model.joint("slider").dofadr[0] + axis])
        half = len(vel) // 2
        accel = (vel[-1] - vel[half]) / ((len(vel) - 1 - half) * model.opt.timestep)
        inertia = params.mass if axis == 0 else model.body_inertia[body][2]
        out[name] = load - inertia * accel
    out["c"] = out["m_max"] / out["f_max"]
    return out


def _availability() -> str | None:
    return None if importlib.util.find_spec("mujoco") else "the mujoco package is not installed"


def make(cfg: MujocoPlantParams, params: SliderParams, x0: np.ndarray,
         slip_threshold: float) -> MujocoPushingPlant:
    """The MuJoCo plant started at x0 (it reads modes with its own `slip_threshold_mps`)."""
    return MujocoPushingPlant(params, cfg, x0)


PLANTS.register(PlantKind(name="mujoco", config=MujocoPlantParams, world="pusher_slider",
                          make=make, availability=_availability))
