"""The simulated rig's profile, declared in an experiment's YAML before any run: the block and
the table (the paper's hardware block by default: 0.1 m, 1 kg, ground friction 0.4), the pusher
drive, the pose tracker, the watchdog, the scripted external pushes and the clock's time scale.
"""
from __future__ import annotations

from pydantic import Field

from formulations.pusher_slider.model import SliderParams
from common.schema import Strict
from plants.mujoco_pusher import MujocoPlantParams

HARDWARE_BLOCK = SliderParams(side=0.1, mass=1.0, mu_ground=0.4)


class PusherDrive(Strict):
    """A position-controlled arm's pusher as a velocity-commanded axis pair: the commanded
    velocity (world frame) reached through a first-order response of time constant
    `time_constant_s`, its speed (m/s) and acceleration (m/s^2) clipped; the pusher's pose read
    back at `feedback_rate_hz` after `feedback_latency_s` (joint encoders, exact)."""

    time_constant_s: float = Field(0.05, gt=0)
    speed_max_mps: float = Field(0.3, gt=0)
    accel_max_mps2: float = Field(2.0, gt=0)
    feedback_rate_hz: float = Field(100.0, gt=0)
    feedback_latency_s: float = Field(0.005, ge=0)


class Tracker(Strict):
    """The block's pose as a camera with AprilTags reports it: captured at `rate_hz`, published
    `latency_s` later, with Gaussian noise (standard deviations, m and rad), a frame dropped
    with probability `drop_rate`."""

    rate_hz: float = Field(30.0, gt=0)
    latency_s: float = Field(0.03, ge=0)
    position_noise_m: float = Field(3e-4, ge=0)
    angle_noise_rad: float = Field(5e-3, ge=0)
    drop_rate: float = Field(0.0, ge=0, lt=1)


class ExternalPush(Strict):
    """An impulse (N s) on the block `time_s` after the stage begins tracking (rig clock), at
    `point_m` (block frame, m) along `direction` (world frame, normalised here)."""

    time_s: float = Field(ge=0)
    point_m: tuple[float, float] = (0.0, 0.0)
    direction: tuple[float, float]
    impulse_ns: float = Field(gt=0)


class RigProfile(Strict):
    """Everything the simulated rig is: `time_scale` is its clock's rate (hardware.clock),
    `tick_s` its physics-and-I/O period (rig time), `watchdog_s` the longest it holds a command
    without a fresh one before it stops the pusher (latched until the rig restarts),
    `starved_lag_s` how far (rig s) it may fall behind its clock before it reports itself
    starved by the machine (a failed trial with a starved rig is retried, not a result)."""

    block: SliderParams = HARDWARE_BLOCK
    physics: MujocoPlantParams = MujocoPlantParams()
    pusher: PusherDrive = PusherDrive()
    tracker: Tracker = Tracker()
    pushes: list[ExternalPush] = []
    watchdog_s: float = Field(0.2, gt=0)
    time_scale: float = Field(1.0, gt=0, le=1)
    tick_s: float = Field(0.002, gt=0)
    starved_lag_s: float = Field(0.1, gt=0)
    seed: int = 0
