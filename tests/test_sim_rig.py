"""The simulated rig and the rig protocol: the ROS 2 message types round-trip over DDS on
loopback, the pusher's drive keeps its limits, a push moves the block as an impulse should, and
the rig's watchdog stops the pusher when the process commanding it is killed with SIGKILL."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from hardware.bus import Bus, take
from hardware.clock import RigClock
from hardware.messages import planar, planar_pose, status, velocity, velocity_command
from hardware.rig_profile import HARDWARE_BLOCK, PusherDrive, RigProfile
from hardware import sim_rig
from hardware.sim_rig import DriveState, SimulatedRig
from plants.mujoco_pusher import MujocoPushingPlant

ROOT = Path(__file__).resolve().parents[1]
SCALE = 0.5  # the rig's clock at half the host's: a loaded CI machine keeps up


def _domain() -> int:
    """A DDS domain of this test process's own (tests in parallel do not hear each other)."""
    return 100 + os.getpid() % 100


def _until(predicate, timeout_s: float, poll_s: float = 0.01):
    end = time.time() + timeout_s
    while time.time() < end:
        value = predicate()
        if value:
            return value
        time.sleep(poll_s)
    raise AssertionError(f"not seen within {timeout_s} s")


def test_the_messages_round_trip_over_dds_with_their_ros2_types():
    bus = Bus(_domain(), "roundtrip")
    pose_r, cmd_r, st_r = bus.reader("block_pose"), bus.reader("pusher_command"), \
        bus.reader("rig_status")
    pose_w, cmd_w, st_w = bus.writer("block_pose"), bus.writer("pusher_command"), \
        bus.writer("rig_status")
    assert bus.topic_name("block_pose") == "rt/roundtrip/block_pose"
    assert pose_w.topic.typename == "geometry_msgs::msg::dds_::PoseStamped_"
    assert cmd_w.topic.typename == "geometry_msgs::msg::dds_::TwistStamped_"
    pose_w.write(planar_pose(1765000000.25, 0.5, -0.1, 2.5))
    cmd_w.write(velocity_command(1765000000.5, 0.03, -0.02))
    st_w.write(status(1765000000.75, 7, "stopped", "watchdog", 0.5))
    stamp, pose = planar(_until(lambda: take(pose_r), 5.0)[0])
    assert stamp == pytest.approx(1765000000.25, abs=1e-9)
    np.testing.assert_allclose(pose, [0.5, -0.1, 2.5], atol=1e-12)
    stamp, v = velocity(_until(lambda: take(cmd_r), 5.0)[0])
    np.testing.assert_allclose(v, [0.03, -0.02])
    st = _until(lambda: take(st_r), 5.0)[0]
    assert (st.heartbeat, st.state, st.stop_reason, st.time_scale) == (7, "stopped", "watchdog", 0.5)


def test_the_drive_holds_its_speed_and_acceleration_limits():
    drive = PusherDrive(time_constant_s=0.01, speed_max_mps=0.2, accel_max_mps2=1.0)
    state, dt = DriveState(drive), 0.002
    speeds = [np.hypot(*state.update(np.array([3.0, 4.0]), dt)) for _ in range(500)]
    steps = np.diff(np.r_[0.0, speeds])
    assert max(speeds) == pytest.approx(0.2)
    assert np.all(steps <= drive.accel_max_mps2 * dt + 1e-12)


def test_a_push_changes_the_blocks_velocity_by_impulse_over_mass():
    plant = MujocoPushingPlant(HARDWARE_BLOCK, RigProfile().physics, np.zeros(4))
    plant.place_pusher(np.array([-0.5, 0.0]))
    body_dof = plant.model.joint("slider").dofadr[0]
    plant.apply_impulse(np.array([0.0, 0.0]), np.array([0.0, 0.2]))
    np.testing.assert_allclose(plant.data.qvel[body_dof:body_dof + 3],
                               [0.0, 0.2 / HARDWARE_BLOCK.mass, 0.0], atol=1e-9)
    assert plant.data.qvel[body_dof + 5] == pytest.approx(0.0, abs=1e-9)
    # off the centre the block turns as well, the right way round
    plant.apply_impulse(np.array([0.05, 0.0]), np.array([0.0, 0.2]))
    assert plant.data.qvel[body_dof + 5] > 0


def test_a_rig_that_fell_behind_its_clock_takes_each_command_at_its_stamp(monkeypatch):
    """A rig process stalled by a loaded machine reads at one late tick every command sent
    meanwhile; catching up tick by tick, it applies each at the tick of its stamp (taking them
    all at once, it then heard nothing for the rest of the stall and its watchdog stopped it
    while the stage was commanding every period)."""
    rig = SimulatedRig({"profile": {"time_scale": SCALE, "watchdog_s": 0.2},
                        "block_start": [0.0, 0.0, 0.0], "pusher_start": [-0.3, 0.0],
                        "domain": _domain(), "namespace": f"lag{os.getpid()}",
                        "duration_s": 1.0})
    sent = [(k / 30, np.array([0.01 * k, 0.0])) for k in range(10)]  # 0.3 s of commands, 30 Hz
    queued = [[velocity_command(rig.t0 + t, *v) for t, v in sent]]
    monkeypatch.setattr(sim_rig, "take", lambda reader: queued.pop() if queued else [])
    tick = rig.profile.tick_s
    for k in range(int(0.3 / tick) + 1):
        t = k * tick
        rig._read_commands(t)
        latest = max(i for i, (stamp, _) in enumerate(sent)
                     if stamp <= t + sim_rig.STAMP_RESOLUTION_S)
        np.testing.assert_array_equal(rig.command, sent[latest][1])
        assert t - rig.last_command_t <= rig.profile.watchdog_s
    assert rig.state == "active" and not rig.arrived


COMMANDER = """
import sys, time
sys.path.insert(0, {root!r})
from hardware.bus import Bus
from hardware.clock import RigClock
from hardware.messages import velocity_command
clock = RigClock({scale}, {origin})
out = Bus({domain}, {namespace!r}).writer("pusher_command")
while True:
    now = clock.now()
    out.write(velocity_command(now, 0.1, 0.0))
    clock.sleep_until(now + 1 / 30)
"""


@pytest.fixture
def rig(tmp_path):
    clock = RigClock(SCALE)
    setup = {"profile": {"time_scale": SCALE, "watchdog_s": 0.2, "seed": 3},
             "block_start": [0.0, 0.0, 0.0], "pusher_start": [-0.3, 0.0], "domain": _domain(),
             "namespace": f"rig{os.getpid()}", "origin": clock.origin, "duration_s": 20.0,
             "truth": str(tmp_path / "truth.npz")}
    (tmp_path / "setup.json").write_text(json.dumps(setup))
    proc = subprocess.Popen([sys.executable, "-m", "hardware.sim_rig", "--setup",
                             str(tmp_path / "setup.json")], cwd=ROOT)
    yield clock, setup, proc
    proc.send_signal(signal.SIGTERM)
    proc.wait(timeout=30)


def test_the_watchdog_stops_the_pusher_when_its_commander_is_killed(rig, tmp_path):
    clock, setup, proc = rig
    bus = Bus(setup["domain"], setup["namespace"])
    poses, states = bus.reader("pusher_pose"), bus.reader("rig_status")
    commander = subprocess.Popen([sys.executable, "-c", COMMANDER.format(
        root=str(ROOT), scale=SCALE, origin=clock.origin, domain=setup["domain"],
        namespace=setup["namespace"])])
    try:
        seen: list[tuple[float, np.ndarray]] = []

        def moving():
            seen.extend(planar(m) for m in take(poses))
            return len(seen) > 10 and seen[-1][1][0] - seen[-10][1][0] > 1e-3
        _until(moving, 60.0)
    finally:
        commander.send_signal(signal.SIGKILL)
        commander.wait()
    killed_at = clock.now()

    def stopped():
        return [s for s in take(states) if s.state == "stopped"]
    stop = _until(stopped, 30.0)[0]
    assert stop.stop_reason.startswith("watchdog")
    # from then on the pusher stays where it came to rest
    seen.clear()
    clock.sleep_until(clock.now() + 0.5)
    seen.extend(planar(m) for m in take(poses))
    late = np.array([(t, *p[:2]) for t, p in seen if t > killed_at + 0.2 + 0.3])
    assert len(late) > 5
    # at rest: the drive's first-order response leaves a creep of micrometres a second
    speed = np.hypot(*np.ptp(late[:, 1:], axis=0)) / np.ptp(late[:, 0])
    assert speed < 1e-4
