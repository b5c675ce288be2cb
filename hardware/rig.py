"""The rig a hardware trial runs against, behind one switch (`RigConfig.kind`): the simulated
rig, started as its own process for the trial (hardware.sim_rig), or a rig already on the DDS
network (a lab's ROS 2 system). Both have one interface (`Rig`): `start()`, `link(clock,
log)` (the stage's RigLink on the rig's topics, every message into `log`), and `stop(log_path)`,
which returns what the trial is judged on (`Truth`); `rig_for(config, ...)` is the switch.

Frames and units: world frame, m, rad, s on the rig's clock (hardware.clock).
"""
from __future__ import annotations

import json
import os
import secrets
import signal
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Literal, Protocol

import numpy as np
from pydantic import Field

from common.schema import Strict
from hardware.bus import Bus
from hardware.clock import RigClock
from hardware.mcap_log import observed
from hardware.rig_profile import RigProfile
from hardware.stage import RigLink

ROOT = Path(__file__).resolve().parents[1]


class SimRig(Strict):
    """The simulated rig: its profile, and where the pusher starts (m behind the pushed face's
    centre, along its normal)."""

    profile: RigProfile = RigProfile()
    pusher_start_m: float = Field(0.05, gt=0)


class DdsRig(Strict):
    """A rig on the DDS network (a lab's ROS 2 system): discovery on loopback only, or as
    CYCLONEDDS_URI configures it; the real pusher's radius (m); the arming token."""

    loopback: bool = False
    pusher_radius_m: float = Field(0.005, gt=0)
    token: str = Field("", description=(
        "the arming token the stage's commands carry (frame id world#<token>), the one the "
        "rig's driver is given to obey; its own watchdog and that check are the driver's"))


class RigConfig(Strict):
    """Which rig a trial runs against (`kind`, `--rig` on the command line), on DDS domain
    `domain` under `namespace` (the simulated rig's gets the trial's process id appended, so
    concurrent runs do not hear each other)."""

    kind: Literal["sim", "dds"] = "sim"
    domain: int = Field(42, ge=0, le=232)
    namespace: str = "stc"
    sim: SimRig = SimRig()
    dds: DdsRig = DdsRig()

    @property
    def pusher_radius_m(self) -> float:
        return self.sim.profile.physics.pusher_radius_m if self.kind == "sim" \
            else self.dds.pusher_radius_m

    @property
    def time_scale(self) -> float:
        return self.sim.profile.time_scale if self.kind == "sim" else 1.0


@dataclass
class Truth:
    """What a trial is judged on: `poses` with keys t (n,), block (n, 3), pusher (n, 2), pushes
    (k, 5), and the simulated rig's own counters (lag_max_s, foreign_commands); `known` says
    whether they are the simulation's truth (True) or what the rig's tracker reported."""

    poses: dict
    known: bool


class Rig(Protocol):
    namespace: str

    def start(self) -> None: ...

    def link(self, clock: RigClock, log) -> RigLink: ...

    def stop(self, log_path: Path | None) -> Truth: ...


class SimulatedRig:
    """hardware.sim_rig as a process of its own for `duration_s` (rig s), the block at
    `block_start` (x, y, theta) and the pusher `pusher_start_m` behind the face at the block's
    -x side (in the block's frame), on a namespace and an arming token of its own."""

    def __init__(self, config: RigConfig, clock: RigClock, block_start: np.ndarray,
                 duration_s: float):
        self.config, self.clock = config, clock
        self.namespace = f"{config.namespace}_{os.getpid()}"
        self.token = secrets.token_hex(8)
        self._folder = tempfile.TemporaryDirectory(prefix="stc_cip_rig_")
        sim = config.sim
        x, y, theta = np.asarray(block_start, float)[:3]
        behind = 0.5 * sim.profile.block.side + sim.profile.physics.pusher_radius_m \
            + sim.pusher_start_m
        self.setup = {"profile": sim.profile.model_dump(mode="json"),
                      "block_start": [float(x), float(y), float(theta)],
                      "pusher_start": [x - np.cos(theta) * behind, y - np.sin(theta) * behind],
                      "domain": config.domain, "namespace": self.namespace,
                      "origin": clock.origin, "duration_s": duration_s,
                      "truth": str(Path(self._folder.name) / "truth.npz"), "token": self.token}
        self.proc: subprocess.Popen | None = None

    @property
    def setup_file(self) -> Path:
        return Path(self._folder.name) / "setup.json"

    def start(self) -> None:
        self.setup_file.write_text(json.dumps(self.setup))
        self.proc = subprocess.Popen([sys.executable, "-m", "hardware.sim_rig", "--setup",
                                      str(self.setup_file)], cwd=ROOT)

    def link(self, clock: RigClock, log) -> RigLink:
        return RigLink(Bus(self.config.domain, self.namespace), clock, log, token=self.token)

    def stop(self, log_path: Path | None = None) -> Truth:
        """Ends the process (SIGTERM: it writes its truth and exits) and reads its truth."""
        try:
            if self.proc is not None:
                self.proc.send_signal(signal.SIGTERM)
                self.proc.wait(timeout=60)
            truth = Path(self.setup["truth"])
            if not truth.exists():
                code = self.proc.returncode if self.proc is not None else None
                raise RuntimeError(f"the simulated rig wrote no truth (exit code {code})")
            return Truth(dict(np.load(truth)), known=True)
        finally:
            self._folder.cleanup()


class NetworkRig:
    """A rig already running on the DDS network: nothing to start or stop here; a trial is
    judged on what its tracker published (hardware.mcap_log.observed)."""

    def __init__(self, config: RigConfig):
        self.config = config
        self.namespace = config.namespace

    def start(self) -> None:
        pass

    def link(self, clock: RigClock, log) -> RigLink:
        return RigLink(Bus(self.config.domain, self.namespace, self.config.dds.loopback), clock,
                       log, token=self.config.dds.token)

    def stop(self, log_path: Path | None) -> Truth:
        return Truth(observed(log_path) if log_path is not None else {}, known=False)


def rig_for(config: RigConfig, clock: RigClock, block_start: np.ndarray,
            duration_s: float) -> Rig:
    """The rig `config.kind` names; the simulated one lives `duration_s` (rig s) with the block
    at `block_start`."""
    if config.kind == "sim":
        return SimulatedRig(config, clock, block_start, duration_s)
    return NetworkRig(config)

