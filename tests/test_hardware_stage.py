"""The hardware stage: its safety limits on hand-made cases, its estimate, and short trials
against the simulated rig in separate processes over loopback DDS, the rig's clock slowed
(no timing is asserted: a loaded machine misses deadlines, and what the stage does then is
what is checked)."""
import os
from pathlib import Path

import numpy as np
import pytest

from formulations.pusher_slider.model import SliderParams
from hardware.clock import RigClock
from hardware.estimator import Estimator
from hardware.mcap_log import read, ros2msg
from hardware.replay import ReplayClock, ReplayLink, replay
from hardware.messages import PoseStamped, velocity
from hardware.route import away, next_waypoint
from hardware.safety import Safety, SafetyLimits
from hardware.stage import Stage, StageParams
from pipeline.config import load_experiment
from pipeline.tasks import hw_pushing
from pipeline.recording import Verdict, read_application_id, read_series, read_verdict
from pipeline.tasks.hw_stage import make_stage
from pipeline.tasks.pushing.recovery import per_push_text, recoveries
from pipeline.tasks.hw_recording import record_hardware
from conftest import descendant_pids

ROOT = Path(__file__).resolve().parents[1]
LIMITS = SafetyLimits(workspace_x_m=(-0.3, 0.8), workspace_y_m=(-0.3, 0.3), speed_max_mps=0.2,
                      accel_max_mps2=1.0, pose_age_max_s=0.25, solve_failures_max=3,
                      deadline_misses_max=3)


@pytest.mark.parametrize("act, reason", [
    (lambda s: s.check_poses(np.array([0.9, 0.0]), np.zeros(2), 0.0), "workspace: the block"),
    (lambda s: s.check_poses(np.zeros(2), np.array([0.0, -0.4]), 0.0), "workspace: the pusher"),
    (lambda s: s.check_poses(np.zeros(2), np.zeros(2), 0.3), "stale pose"),
    (lambda s: [s.count_solve(False) for _ in range(3)], "solver: 3 failed"),
    (lambda s: [s.count_deadline(False) for _ in range(3)], "deadline: 3 missed"),
    (lambda s: s.shape(np.array([0.2, 0.0]), np.array([0.795, 0.0]), 0.1),
     "workspace: the command"),
    (lambda s: s.shape(np.array([np.nan, 0.0]), np.zeros(2), 0.1), "command: not a finite"),
    (lambda s: s.check_poses(np.array([0.0, np.nan]), np.zeros(2), 0.0), "pose: not a finite"),
])
def test_every_safety_stop_fires_on_its_cause(act, reason):
    safety = Safety(LIMITS)
    act(safety)
    assert safety.reason is not None and safety.reason.startswith(reason)
    np.testing.assert_array_equal(safety.shape(np.array([0.1, 0.0]), np.zeros(2), 0.1), 0.0)


def test_failures_and_misses_stop_only_when_they_come_in_a_row():
    safety = Safety(LIMITS)
    for ok in (False, False, True, False, False, True):
        safety.count_solve(ok)
        safety.count_deadline(ok)
    assert safety.reason is None


def test_commands_are_held_to_the_speed_and_acceleration_limits():
    safety, period = Safety(LIMITS), 0.05
    sent = [safety.shape(np.array([3.0, 4.0]), np.zeros(2), period) for _ in range(10)]
    speeds = np.hypot(*np.array(sent).T)
    assert np.all(np.diff(np.r_[0.0, speeds]) <= LIMITS.accel_max_mps2 * period + 1e-12)
    assert speeds[-1] == pytest.approx(LIMITS.speed_max_mps)
    assert safety.clipped == 10 and safety.reason is None


def test_the_estimate_reads_the_contact_point_and_the_gap_in_the_block_frame():
    est = Estimator(SliderParams(side=0.1, mass=1.0, mu_ground=0.4), pusher_radius_m=0.005)
    block = np.array([0.2, 0.1, np.pi / 2])  # the pushed face (-x of the block) faces -y
    pusher = np.array([0.2 - 0.01, 0.1 - 0.05 - 0.005 - 0.003])
    x = est.state(block, pusher)
    np.testing.assert_allclose(x, [0.2, 0.1, np.pi / 2, 0.01], atol=1e-12)
    assert est.gap(x[:3], pusher) == pytest.approx(0.003)
    # a pusher whose centre slid 8 mm past the face's end, on the face's plane or beside the
    # block, is off the face (the letter e: it ran beside the block, counted in contact,
    # until a workspace stop)
    for ahead in (0.005, 0.02):
        beside = np.array([0.2 + 0.05 + 0.008, 0.1 - 0.05 - 0.005 + ahead])
        assert est.gap(block, beside) == pytest.approx(0.008 - 0.005)
    corner = np.array([0.2 + 0.05 + 0.006, 0.1 - 0.05 - 0.005 - 0.008])
    assert est.gap(block, corner) == pytest.approx(np.hypot(0.013, 0.006) - 0.005)
    # the heading stays continuous across the +-pi cut
    assert est.state(np.array([0, 0, np.pi - 0.01]), pusher)[2] == pytest.approx(np.pi - 0.01)
    assert est.state(np.array([0, 0, -np.pi + 0.01]), pusher)[2] == pytest.approx(np.pi + 0.01)
    # held still without an input; moved along the push with one
    np.testing.assert_array_equal(est.predict(x, None, 0.1), x)
    moved = est.predict(np.zeros(4), np.array([0.5, 0.0, 0.0]), 0.1)
    assert moved[0] > 0 and abs(moved[1]) < 1e-12


def _square_distance(p: np.ndarray, half: float) -> float:
    """Distance (m) from p to the square of half side `half` about the origin (< 0 inside)."""
    q = np.abs(p) - half
    return float(np.hypot(*np.maximum(q, 0.0)) + min(max(q[0], q[1]), 0.0))


def _kinematic_stage(radius: float = 0.005) -> Stage:
    """A stage for its approach alone: no controller, no rig (the 0.1 m block)."""
    return Stage(StageParams(safety=LIMITS), None, None, 1.0,
                 SliderParams(side=0.1, mass=1.0, mu_ground=0.4), radius, link=None, clock=None)


@pytest.mark.parametrize("start", [
    (0.12, 0.0),      # ahead of the block (where the letter e's regain left it)
    (0.03, -0.066),   # beside it, close to its side
    (-0.05, -0.063),  # beside the block at the pushed face's end, its disc past it
    (-0.049, -0.057), # where the letter e's loop left it: off the face's end, level with it
    (0.06, 0.058),    # at a front corner
    (-0.09, 0.03),    # behind the pushed face, off its centre
])
def test_the_approach_goes_round_the_block_to_the_face_never_across_it(start):
    """The pusher, moved by the approach's commands (a block held still at a heading), never
    gets into the block and ends touching the pushed face; the retract then leads straight
    away from the block."""
    side, radius = 0.1, 0.005
    stage = _kinematic_stage(radius)
    params = stage.p
    block = np.array([0.3, -0.1, 0.7])
    c, s = np.cos(block[2]), np.sin(block[2])
    rot = np.array([[c, -s], [s, c]])
    pusher = block[:2] + rot @ np.array(start)
    touched, closest = False, np.inf
    for _ in range(3000):
        gap = stage.estimator.gap(block, pusher)
        if stage.estimator.on_face(block, pusher) and gap < params.contact_tol_m:
            touched = True
            break
        pusher = pusher + params.period_s * stage._approach(block, pusher, gap)
        closest = min(closest, _square_distance(rot.T @ (pusher - block[:2]), side / 2))
    assert touched
    assert closest > radius - 1e-3  # the disc never overlaps the block by more than 1 mm
    np.testing.assert_allclose(stage.estimator.block_frame(block, pusher)[1], 0.0, atol=2e-3)
    # the retract leads away from the nearest face wherever the pusher is
    for at in [np.array(start), np.array([-side / 2 - radius, 0.01])]:
        out = away(at, side / 2)
        assert _square_distance(at + 0.01 * out, side / 2) > _square_distance(at, side / 2)


def test_a_pusher_fallen_back_in_front_of_the_face_returns_to_it_at_once():
    """After a separation in front of the face (noise, a shove along the push) the regain goes
    straight back to the face, not round by the standoff point (with 5 mm of tracker noise
    that detour, 3 s a time, took most of a lap)."""
    radius = 0.005
    stage = _kinematic_stage(radius)
    params = stage.p
    block = np.zeros(3)
    pusher = np.array([-0.05 - radius - 0.012, 0.025])
    for _ in range(300):
        gap = stage.estimator.gap(block, pusher)
        if gap < params.contact_tol_m:
            break
        step = params.period_s * stage._approach(block, pusher, gap)
        assert step[0] > 0  # always towards the face
        pusher = pusher + step
    assert stage.estimator.on_face(block, pusher) and gap < params.contact_tol_m


def test_a_pusher_off_the_face_s_end_backs_straight_out():
    """Off the pushed face's end, level with it (the letter e), the route backs straight out
    along the face's normal instead of going down the block's side to its rear corner."""
    assert np.allclose(next_waypoint(np.array([-0.049, -0.057]), 0.05, 0.005, 0.02),
                       [-0.085, -0.057])


def test_a_pusher_off_the_face_is_not_in_contact_however_close():
    est = Estimator(SliderParams(side=0.1, mass=1.0, mu_ground=0.4), pusher_radius_m=0.005)
    block = np.zeros(3)
    assert est.on_face(block, np.array([-0.056, 0.049]))
    assert est.on_face(block, np.array([-0.054, -0.054]))  # its disc on the face's end
    # its disc past the face's end: level with the face, or beside the block at a small gap
    assert not est.on_face(block, np.array([-0.056, 0.0551]))
    assert not est.on_face(block, np.array([-0.02, -0.056]))


def _condition(**changes):
    """hw_line.yaml's condition with its rig slowed to a quarter, a 5 cm line, no stop on
    missed deadlines or failed solves, and the stale-pose limit and the rig's watchdog at 1 s
    and 2 s of rig time (4 and 8 s on the host), the task's fields changed by `changes`
    (dotted paths: values)."""
    cond = load_experiment(ROOT / "experiments" / "hw_line.yaml").condition("nlp_stc")
    task = cond.task.model_dump()
    task["reference"] = {"kind": "line", "length_m": 0.05, "speed_mps": 0.05}
    task["rig"]["sim"]["profile"]["time_scale"] = 0.25
    task["rig"]["sim"]["profile"]["pushes"] = []
    # a slow machine misses deadlines and stalls a process now and then (CI: the rig's
    # watchdog stopped a regain trial): no test but the one about each stop stops on it
    task["stage"]["safety"].update(deadline_misses_max=1000, solve_failures_max=1000,
                                   pose_age_max_s=1.0)
    task["rig"]["sim"]["profile"]["watchdog_s"] = 2.0
    for path, value in changes.items():
        node = task
        *parents, last = path.split(".")
        for key in parents:
            node = node[key]
        node[last] = value
    return cond.model_copy(update={"task": type(cond.task).model_validate(task)})


@pytest.mark.slow  # real time or a long run: make test-slow
def test_a_short_line_against_the_simulated_rig_completes_and_tracks(tmp_path):
    out = hw_pushing.run(_condition(), {}, 300)
    m = out.metrics
    assert m["success"], m["failure_reason"]
    assert m["control_steps"] > 5 and m["tracking_error_mean_m"] < 0.02
    # the tracking solver is built before the first command, not at a tracking step (a limit
    # moving with the time left rebuilt it at every step; a JIT build took 8 s at the first)
    assert m["solver_builds"] == 0
    assert m["estimation_error_mean_m"] < 0.005
    # the block went along the line (the controller lags it, as docs/results.md says of its cost)
    assert out.trajectories["block_true"][0, -1] > 0.025
    # every message of the trial is in its MCAP log, decoded with its ROS 2 schema's type
    logged = list(read(out.attachments[".mcap"]))
    topics = {t for t, _, _ in logged}
    assert topics == {"block_pose", "pusher_pose", "rig_status", "pusher_command", "stage_status",
                      "stage_step"}
    assert sum(t == "block_pose" for t, _, _ in logged) == m["messages_block_pose"]
    times = [t for _, t, _ in logged]
    assert times == sorted(times)
    commands = [velocity(msg)[1] for t, _, msg in logged if t == "pusher_command"]
    assert max(np.hypot(*np.array(commands).T)) > 0.01
    assert "geometry_msgs/Point position" in ros2msg(PoseStamped)
    # the log replays offline to the same commands (up to a solve the live deadline cut short)
    cond = _condition()
    steps = replay(out.attachments[".mcap"],
                   lambda link, clock: make_stage(cond, link, clock, limit_solves=False),
                   cond.task.rig.time_scale)
    limited = next((k for k, st in enumerate(steps) if st["time_limited"]), len(steps))
    tracked = [st for st in steps[:limited] if st["phase"] == "track"]
    assert len(tracked) > 5
    for st in steps[:limited]:
        np.testing.assert_allclose(st["replayed"], st["logged"], rtol=0, atol=1e-12)
    # and each tracking step's solve takes the live solve's iterations (a step that did not
    # solve, as the one that enters tracking: None replayed, 0 logged)
    live = out.trajectories["step_iterations"][out.trajectories["step_phase"] == "track"]
    assert [st["iterations"] or 0 for st in tracked] == list(live[:len(tracked)])
    assert sum(st["iterations"] is not None for st in tracked) > 5
    out.attachments[".mcap"].unlink()
    # its recording holds the block's path, the compute times and the tracking error
    record_hardware(tmp_path / "trial.rrd", "test", out.trajectories,
                    Verdict.of(out.metrics, ("tracking_error_mean_m",), None))
    verdict = read_verdict(tmp_path / "trial.rrd")
    assert verdict.startswith("## SUCCESS" if m["success"] else "## FAILED")
    assert all(reason in verdict for reason in m["failure_reason"].split("; ") if reason)
    assert read_application_id(tmp_path / "trial.rrd") == "stc_cip_hw_pushing"
    series = read_series(tmp_path / "trial.rrd")
    assert len(series["/series/compute_time/step"][0]) == len(out.trajectories["step_time_s"])
    assert series["/series/iterations"][1].sum() == m["iterations"] > 0
    assert np.nanmax(series["/series/tracking_error"][1]) == pytest.approx(
        m["tracking_error_max_m"], abs=0.01)


@pytest.mark.slow  # real time or a long run: make test-slow
def test_the_controller_sees_the_tracker_not_the_truth():
    """With 5 mm of tracker noise the stage's estimate is 5 mm off the truth: the rig's true
    pose never reaches it."""
    out = hw_pushing.run(_condition(**{"rig.sim.profile.tracker.position_noise_m": 0.005,
                                       "rig.sim.profile.tracker.latency_s": 0.0,
                                       "success.tracking_error_mean_m": 1.0}), {}, 300)
    assert out.metrics["estimation_error_mean_m"] > 0.003


@pytest.mark.slow  # real time or a long run: make test-slow
def test_a_stale_pose_stops_the_trial_before_anything_is_pushed():
    out = hw_pushing.run(_condition(**{"rig.sim.profile.tracker.latency_s": 0.5,
                                       "stage.safety.pose_age_max_s": 0.25}), {}, 300)
    assert not out.metrics["success"]
    assert out.metrics["stops"].startswith("stale pose")
    assert out.metrics["control_steps"] == 0


@pytest.mark.slow  # real time or a long run: make test-slow
def test_missed_deadlines_are_counted_answered_and_stop_the_trial_when_repeated():
    """A period no solve fits in: every solve runs out of time, the previous plan's input is
    sent instead (the pusher keeps pushing), the misses and the skipped boundaries are counted,
    and the stage stops after deadline_misses_max of them in a row."""
    out = hw_pushing.run(_condition(**{"stage.period_s": 0.001,
                                       "stage.safety.deadline_misses_max": 10}), {}, 300)
    m = out.metrics
    assert m["stops"] == "deadline: 10 missed in a row"
    assert m["deadline_misses"] == 10 and m["missed_boundaries"] > 0
    pusher = out.trajectories["pusher_true"]
    assert np.ptp(pusher[0]) > 0.01  # the approach and the plan's inputs moved it


def test_rig_trials_run_one_at_a_time_whatever_the_workers():
    from pipeline.runner import effective_workers
    hw = load_experiment(ROOT / "experiments" / "hw_line.yaml").conditions
    planning = load_experiment(ROOT / "experiments" / "qs_planning.yaml").conditions
    assert effective_workers(hw, 2) == 1
    assert effective_workers(planning, 2) == 2


@pytest.mark.parametrize("content, expected", [
    ("x_m,y_m\n0.0,0.0\n", "expected at least two"),
    ("x,y\n0.0,0.0\n0.1,0.0\n", "header naming columns x_m and y_m"),
    ("x_m,y_m\n0.0,0.0\n0.9,0.0\n", "leaves task.stage.safety's workspace"),
])
def test_a_bad_path_file_is_refused_before_anything_moves(tmp_path, content, expected):
    import shutil
    from pipeline.config import ConfigError
    for name in ("hw_line.yaml", "hw_letters.yaml"):
        shutil.copy(ROOT / "experiments" / name, tmp_path / name)
    (tmp_path / "paths").mkdir()
    for letter in "neu":
        shutil.copy(ROOT / "experiments" / "paths" / f"letter_{letter}.csv", tmp_path / "paths")
    (tmp_path / "paths" / "letter_e.csv").write_text(content)
    with pytest.raises(ConfigError) as err:
        load_experiment(tmp_path / "hw_letters.yaml")
    message = str(err.value)
    assert expected in message and "nlp_stc_e" in message
    assert "letter_e.csv" in message or expected.startswith("leaves")  # the path's own file


def _external_rig(cond, seconds: float):
    """The simulated rig started on its own, as a ROS 2 rig would be (hardware.rig's
    SimulatedRig: its namespace and arming token)."""
    from hardware.clock import RigClock
    from hardware.rig import SimulatedRig
    from pipeline.tasks.hw_stage import start_pose
    rig = SimulatedRig(cond.task.rig, RigClock(cond.task.rig.time_scale), start_pose(cond.task),
                       seconds)
    rig.start()
    return rig


@pytest.mark.slow  # real time or a long run: make test-slow
def test_a_trial_against_a_rig_on_dds_runs_judged_on_the_trackers_poses(tmp_path):
    """The stage against a rig it did not start (`rig.kind: dds`, as `--rig dds`): the same
    stage and rows, judged on the tracker's poses (no truth, so no estimation error); its
    rows are never taken from the cache."""
    sim = _condition(**{"rig.sim.profile.time_scale": 1.0})
    rig = _external_rig(sim, 120.0)  # room for a slow solver build
    try:
        dds = _condition(**{"rig.kind": "dds", "rig.namespace": rig.namespace,
                            "rig.dds.loopback": True, "rig.dds.token": rig.token,
                            "rig.sim.profile.time_scale": 1.0,
                            "success.tracking_error_mean_m": 1.0})
        out = hw_pushing.run(dds, {}, 300)
    finally:
        rig.stop()
    m = out.metrics
    assert m["stops"] == "" and m["control_steps"] > 5, m["failure_reason"]
    assert np.isnan(m["estimation_error_mean_m"]) and np.isfinite(m["tracking_error_mean_m"])
    assert out.trajectories["block_true"][0, -1] > 0.02  # the tracker saw the block go along
    out.attachments[".mcap"].unlink()
    kind = dds.task_kind
    assert kind.cacheable(dds) is False and kind.cacheable(sim) is True


@pytest.mark.slow  # real time or a long run: make test-slow
def test_the_dry_run_measures_the_rig_and_moves_nothing():
    from hardware.bus import Bus
    from hardware.clock import RigClock
    from hardware.dry_run import ArrivalLog, dry_run
    from hardware.stage import RigLink
    cond = _condition()
    rig = _external_rig(cond, 20.0)
    try:
        clock = RigClock(cond.task.rig.time_scale)
        link = RigLink(Bus(cond.task.rig.domain, rig.namespace), clock, ArrivalLog())
        figures = dry_run(link, clock, 2.0, cond.task.stage.period_s)
    finally:
        truth = rig.stop().poses
    assert figures["block_pose"]["messages"] > 10 and figures["pusher_pose"]["messages"] > 10
    assert figures["block_pose"]["age_min_s"] >= 0.0  # the tracker's latency and the polling
    assert figures["rig_status"]["heartbeats_missed"] == 0
    assert np.ptp(truth["pusher"][:, 0]) < 1e-6 and np.ptp(truth["pusher"][:, 1]) < 1e-6


@pytest.mark.slow  # real time or a long run: make test-slow
def test_ctrl_c_stops_the_trial_with_zero_commands_and_the_reason_recorded():
    import os
    import signal
    import threading
    cond = _condition(**{"reference.length_m": 0.5})  # 10 s of tracking: the interrupt lands
    timer = threading.Timer(8.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        out = hw_pushing.run(cond, {}, 300)
    finally:
        timer.cancel()
    assert out.metrics["stops"] == "operator: interrupted"
    commands = [velocity(msg)[1] for t, _, msg in read(out.attachments[".mcap"])
                if t == "pusher_command"]
    assert np.allclose(commands[-5:], 0.0)  # it ends on zeros
    out.attachments[".mcap"].unlink()


def test_recovery_is_the_time_to_settle_back_after_each_push_not_a_later_excursion():
    t = np.arange(0.0, 10.0, 0.01)
    err = np.full(t.size, 0.005)
    err[(t >= 3.0) & (t < 4.2)] = 0.03     # push 2 knocks it out for 1.2 s
    err[t >= 9.5] = 0.03                   # an excursion at the end, long after push 1
    pushes = np.array([[1.0, 0, 0, 0, 0], [3.0, 0, 0, 0, 0]])
    rec = recoveries({"pushes": pushes}, t, err, band=0.02)
    assert rec[0] == pytest.approx(0.0)
    assert rec[1] == pytest.approx(1.2, abs=0.011)


def test_each_push_gets_its_own_recovery_in_order_and_one_past_the_path_is_nan():
    t = np.arange(0.0, 10.0, 0.01)
    err = np.full(t.size, 0.005)
    err[(t >= 1.0) & (t < 1.5)] = 0.03     # push 1: 0.5 s out
    err[(t >= 3.0) & (t < 4.2)] = 0.03     # push 2: 1.2 s out
    pushes = np.array([[1.0, 0, 0, 0, 0], [3.0, 0, 0, 0, 0], [12.0, 0, 0, 0, 0]])
    rec = recoveries({"pushes": pushes}, t, err, band=0.02)
    assert len(rec) == 3 and np.isnan(rec[2])
    assert per_push_text(rec) == "0.500 1.200 nan"


@pytest.mark.slow  # real time or a long run: make test-slow
def test_a_push_that_separates_pusher_and_block_is_answered_by_regaining_the_face():
    """A shove along the push sends the block 2 cm ahead: the stage counts the loss, goes back
    to the face's centre, touches it again and completes the line."""
    out = hw_pushing.run(_condition(**{
        "reference.length_m": 0.1,
        "rig.sim.profile.pushes": [{"time_s": 0.5, "point_m": [0.0, 0.0],
                                    "direction": [1.0, 0.0], "impulse_ns": 0.4}],
        "success.tracking_error_mean_m": 1.0}), {}, 300)
    m, tr = out.metrics, out.trajectories
    out.attachments[".mcap"].unlink()
    assert m["contact_losses"] >= 1 and m["status"] == "completed", m["stops"]
    # the truth: the pusher's surface off the pushed face after the shove, then on it again
    block, pusher = tr["block_true"], tr["pusher_true"]
    c, s = np.cos(block[2]), np.sin(block[2])
    dx, dy = pusher[0] - block[0], pusher[1] - block[1]
    gap = -(c * dx + s * dy) - 0.05 - 0.005
    touched = np.argmax(np.abs(gap) < 1e-3)  # the approach (from 5 cm behind the face) done
    shoved = touched + np.argmax(gap[touched:] > 0.01)
    assert shoved > touched > 0 and np.any(np.abs(gap[shoved:]) < 1e-3)
    assert np.all(np.abs(-s * dx + c * dy) < 0.05)  # never past the face's ends


def test_the_solvers_are_built_before_the_rig_starts(monkeypatch):
    """A JIT build takes seconds: done after the rig started, it came out of the simulated
    rig's lifetime (a trial with two JIT builds stopped on 'rig stopped: duration reached')."""
    from hardware.rig import SimulatedRig
    from solvers import casadi_nlp

    class RigStarted(Exception):
        pass

    def start_rig(*args):
        raise RigStarted(len(casadi_nlp._CACHE))

    cond = _condition()
    cond = cond.model_copy(update={"solver": cond.solver.model_copy(update={"jit": False})})
    casadi_nlp._CACHE.clear()
    monkeypatch.setattr(SimulatedRig, "start", start_rig)
    with pytest.raises(RigStarted) as started:
        hw_pushing.run(cond, {}, 300)
    assert started.value.args[0] == 2  # the first plan's IPOPT and the tracking one (its limit)


@pytest.mark.parametrize("block, pusher", [
    ([np.nan, 0.0, 0.0], [-0.1, 0.0]),   # a tracker that lost the block
    ([0.0, 0.0, 0.0], [np.inf, 0.0]),
])
def test_a_pose_that_is_not_a_number_stops_the_step_before_any_plan(block, pusher):
    link, clock = ReplayLink(), ReplayClock(1.0)
    stage = make_stage(_condition(), link, clock)
    stage.first_plan = stage.ctrl.solve = lambda *a: pytest.fail("planned from such a pose")
    link.block, link.pusher = (0.0, np.array(block)), (0.0, np.array(pusher))
    stage.start = 0.0
    clock.readings.append(0.0)
    assert stage.step(0.0, 0.0)
    assert stage.safety.reason == "pose: not a finite number"
    np.testing.assert_array_equal(link.sent, [np.zeros(2)])


class _Link(ReplayLink):
    """A replay's link that a live run can drive: nothing to poll, the statuses kept."""

    def __init__(self):
        super().__init__()
        self.states = []

    def poll(self):
        pass

    def publish_status(self, t, state, reason, scale):
        self.states.append((state, reason))


def test_an_error_in_the_control_loop_sends_a_zero_command_and_the_stop_then_raises():
    link = _Link()
    stage = make_stage(_condition(), link, RigClock(1.0))

    def broken(now, boundary):
        raise RuntimeError("boom")

    stage._step = broken
    with pytest.raises(RuntimeError, match="boom"):
        stage.run()
    np.testing.assert_array_equal(link.sent, [np.zeros(2)])
    assert link.states[-1] == ("stopped", "stage error: RuntimeError: boom")
    assert stage.log.stop_reason == "stage error: RuntimeError: boom"


def _cmdline(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()
    except OSError:
        return ""


@pytest.mark.slow  # real time or a long run: make test-slow
def test_a_controller_killed_mid_trial_leaves_its_log_readable_and_no_rig_running(tmp_path):
    """kill -9 of the trial's process (the controller) mid-trial: the rig it started exits
    within a second, the MCAP log it was writing holds every message but the last control
    periods', and the next run keeps that log in logs/unfinished/ and clears the scratch."""
    import signal
    import subprocess
    import sys
    import time
    from hardware.mcap_log import read
    command = [sys.executable, "-m", "pipeline", "run", str(ROOT / "experiments" / "hw_line.yaml"),
               "--only", "nlp_stc_rti", "--trial", "0", "--out", str(tmp_path)]
    run = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        deadline, rig, scratch = time.monotonic() + 240, None, tmp_path / "hw_line" / ".scratch"
        while time.monotonic() < deadline and rig is None:
            rig = next((p for p in descendant_pids(run.pid) if "hardware.sim_rig" in _cmdline(p)),
                       None)
            time.sleep(0.2)
        assert rig is not None, "no rig started"
        time.sleep(6.0)                                     # the trial under way
        logs = list(scratch.rglob("*.mcap"))
        controller = next(p for p in descendant_pids(run.pid) if "sandbox_child" in _cmdline(p))
        os.kill(controller, signal.SIGKILL)
        killed = time.monotonic()
        while Path(f"/proc/{rig}").exists() and "Z" not in Path(f"/proc/{rig}/stat").read_text() \
                .rsplit(")", 1)[1].split()[0] and time.monotonic() - killed < 5:
            time.sleep(0.05)
        assert time.monotonic() - killed < 1.5, "the rig outlived its stage by more than 1 s"
    finally:
        os.killpg(run.pid, signal.SIGKILL)
        run.wait()
    assert len(logs) == 1
    topics = [topic for topic, _, _ in read(logs[0])]
    assert topics.count("pusher_command") > 30 and "rig_status" in topics
    from pipeline.trial import clear_stale_scratch
    kept = clear_stale_scratch(tmp_path / "hw_line")
    assert len(kept) == 1 and kept[0].parent.name == "unfinished"
    assert len(list(read(kept[0]))) == len(topics) and not list(scratch.glob("*"))


@pytest.mark.slow  # real time or a long run: make test-slow
def test_the_rig_obeys_only_the_stage_that_armed_it(tmp_path):
    """A second publisher on the rig's topic (a stray `ros2 topic pub`, a replayed log, a
    second run) neither moves the rig nor wakes it: its commands, without the arming token
    or with another, are dropped and counted, and feed no watchdog; the stage's own, with it,
    drive the pusher."""
    import time
    from hardware.bus import Bus, take
    from hardware.messages import planar, velocity_command
    cond = _condition(**{"rig.sim.profile.time_scale": 1.0})
    rig_process = _external_rig(cond, 8.0)
    bus = Bus(cond.task.rig.domain, rig_process.namespace)
    command, poses, rig = bus.writer("pusher_command"), bus.reader("pusher_pose"), \
        bus.reader("rig_status")
    try:
        last = [None]

        def pusher_after(seconds, token):
            deadline = time.monotonic() + seconds
            while time.monotonic() < deadline or last[0] is None:
                command.write(velocity_command(time.time(), 0.05, 0.0, token=token))
                for msg in take(poses):
                    last[0] = planar(msg)[1][:2]
                time.sleep(0.02)
            return last[0], [m.state for m in take(rig)]
        start, _ = pusher_after(1.0, "")                         # no token
        moved_stray, states = pusher_after(1.0, "not-the-token")  # another stage's
        assert np.hypot(*(moved_stray - start)) < 1e-4 and "active" not in states, states
        armed, states = pusher_after(1.0, rig_process.token)
        assert np.hypot(*(armed - start)) > 0.01 and "active" in states
        watchdog = cond.task.rig.sim.profile.watchdog_s
        _, states = pusher_after(watchdog + 1.0, "")            # strays alone: it stops
        assert "stopped" in states, states
    finally:
        rig_process.proc.wait(timeout=60)  # its duration reached
    truth = rig_process.stop().poses
    assert int(truth["foreign_commands"]) > 50


def test_an_inverted_workspace_is_called_inverted():
    from pydantic import ValidationError
    with pytest.raises(ValidationError, match=r"workspace_x_m: \[0.5, -0.5\] is inverted or "
                                              r"empty; expected \[min, max\]"):
        SafetyLimits(workspace_x_m=(0.5, -0.5), workspace_y_m=(-0.5, 0.5))


@pytest.mark.slow  # real time or a long run: make test-slow
def test_a_failed_trial_whose_rig_the_machine_starved_is_retried_not_a_result(tmp_path):
    """The rig process paused for 1.5 s of host time (as a starved machine pauses it) falls
    behind its clock; a trial that then fails is the machine's doing: status 'machine', which
    the next run recomputes (regression: such a row was cached as a result)."""
    import signal
    import threading
    import time
    cond = _condition(**{"success.tracking_error_mean_m": 1e-9,   # fails whatever happens
                         "rig.sim.profile.starved_lag_s": 0.1})

    def stall_the_rig():
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            rig = next((p for p in descendant_pids(os.getpid())
                        if "hardware.sim_rig" in _cmdline(p)), None)
            if rig is not None:
                time.sleep(4.0)
                os.kill(rig, signal.SIGSTOP)
                time.sleep(1.5)
                os.kill(rig, signal.SIGCONT)
                return
            time.sleep(0.1)
    staller = threading.Thread(target=stall_the_rig, daemon=True)
    staller.start()
    out = hw_pushing.run(cond, {}, 300)
    staller.join(timeout=10)
    m = out.metrics
    assert m["rig_lag_max_s"] > 0.2, m["rig_lag_max_s"]
    assert m["status"] == "machine" and m["failure_reason"].startswith("starved: the simulated "
                                                                       "rig fell")
    out.attachments[".mcap"].unlink()


def test_a_path_leaving_the_workspace_is_named_beside_an_error_elsewhere_in_its_condition(
        tmp_path):
    """The reference-against-workspace check runs with the task, so a bad key in the same
    condition's solver does not hide it (regression: only the field error was listed)."""
    import shutil
    from pipeline.config import ConfigError
    for name in ("hw_line.yaml", "hw_letters.yaml"):
        shutil.copy(ROOT / "experiments" / name, tmp_path / name)
    (tmp_path / "paths").mkdir()
    for letter in "neu":
        shutil.copy(ROOT / "experiments" / "paths" / f"letter_{letter}.csv", tmp_path / "paths")
    (tmp_path / "paths" / "letter_e.csv").write_text("x_m,y_m\n0.0,0.0\n0.9,0.0\n")
    text = (tmp_path / "hw_letters.yaml").read_text()
    old = "  - name: nlp_stc_e\n    formulation: *stc\n    solver: *ipopt_warm\n"
    assert old in text
    (tmp_path / "hw_letters.yaml").write_text(text.replace(
        old, "  - name: nlp_stc_e\n    formulation: *stc\n    solver: {name: ipopt, tolx: 1}\n"))
    with pytest.raises(ConfigError) as err:
        load_experiment(tmp_path / "hw_letters.yaml")
    mine = [e for e in err.value.errors if "nlp_stc_e" in e]
    assert any("tolx" in e for e in mine) and any("leaves task.stage.safety's workspace" in e
                                                  for e in mine), mine


def test_a_trials_failed_solves_are_named_by_status_with_their_longest_run():
    from pipeline.tasks.hw_pushing import failed_solves
    statuses = np.array(["Solve_Succeeded", "Maximum_WallTime_Exceeded", "Restoration_Failed",
                         "Maximum_WallTime_Exceeded", "Solve_Succeeded",
                         "Maximum_WallTime_Exceeded", "Solved_To_Acceptable_Level"])
    ok = np.array([True, False, False, False, True, False, True])
    assert failed_solves(statuses, ok) == ("Maximum_WallTime_Exceeded 3, Restoration_Failed 1", 3)
    assert failed_solves(statuses[:1], ok[:1]) == ("", 0)
    assert failed_solves(np.array([]), np.ones(0, bool)) == ("", 0)


def test_a_tracking_solves_limit_is_the_declared_number_of_periods_on_the_hosts_clock():
    params = StageParams(safety=LIMITS, period_s=0.04, solve_limit_periods=2.5)
    stage = Stage(params, None, None, 1.0, SliderParams(side=0.1, mass=1.0, mu_ground=0.4),
                  0.005, link=None, clock=RigClock(0.5))
    assert stage.solve_limit_s() == pytest.approx(2.5 * 0.04 / 0.5)  # rig s at half speed
    assert StageParams(safety=LIMITS).solve_limit_periods == 1.0
    stage.limit_solves = False  # a replay: unlimited by the clock
    assert stage.solve_limit_s() == params.first_plan_limit_s
