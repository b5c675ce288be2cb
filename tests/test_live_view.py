"""Live viewing: a hardware trial streamed to a Rerun viewer as it runs (here a headless
`rerun` server that saves what it receives), and a stream with no viewer holding nothing up."""
import signal
import socket
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
import rerun_cli

from hardware.live_view import QUEUE_STEPS, LiveView
from pipeline.recording import read_series, read_strips
from pipeline.tasks import hw_pushing
from test_hardware_stage import _condition

# the viewer binary itself, so that Ctrl-C reaches the server (it then finishes the file) and
# so does the kill: the `rerun` script in the venv's bin runs it as a child and kills it
# outright on Ctrl-C, and a kill of the script would leave it running
RERUN = Path(rerun_cli.__file__).with_name("rerun")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def viewer(tmp_path):
    """A headless viewer on loopback saving its stream: (url, close), close() stopping it
    (Ctrl-C, so it finishes the file) and returning the saved .rrd's path."""
    port, saved = _free_port(), tmp_path / "live.rrd"
    proc = subprocess.Popen([str(RERUN), "--serve-grpc", "--bind", "127.0.0.1", "--port",
                             str(port), "--save", str(saved)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    url = f"rerun+http://127.0.0.1:{port}/proxy"
    for _ in range(200):  # until it listens
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                break
        time.sleep(0.05)

    def close() -> Path:
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(timeout=30)
            except subprocess.TimeoutExpired:  # never left running (it ignores SIGTERM)
                proc.kill()
                proc.wait()
        return saved
    yield url, close
    close()


def _running(pattern: str) -> list[int]:
    """The pids of this machine's processes whose command line contains `pattern`."""
    pids = []
    for proc in Path("/proc").iterdir():
        try:
            command = (proc / "cmdline").read_bytes().replace(b"\0", b" ").decode()
        except OSError:  # gone meanwhile, or not a process
            continue
        if proc.name.isdigit() and pattern in command:
            pids.append(int(proc.name))
    return pids


@pytest.mark.skipif(not Path("/proc").is_dir(), reason="reads the process table from /proc")
def test_the_viewer_stops_with_every_process_it_started(viewer):
    url, close = viewer
    server = f"--port {url.split(':')[2].split('/')[0]} --save"
    assert _running(server)
    close()
    assert not _running(server)


@pytest.mark.slow  # real time or a long run: make test-slow
def test_a_running_trial_streams_every_step_to_the_viewer(viewer):
    url, close = viewer
    out = hw_pushing.run(_condition(live=url), {}, 300)
    assert out.metrics["success"], out.metrics["failure_reason"]
    out.attachments[".mcap"].unlink()
    saved = close()
    series = read_series(saved)
    solved, steps = out.metrics["control_steps"], len(out.trajectories["step_time_s"])
    assert 5 < solved < steps  # approach and retract steps too
    # one tracking-error point per solved step, the estimate's distance to the reference
    t, err = series["/series/tracking_error"]
    assert len(t) == solved and np.all(np.isfinite(err)) and err.max() < 0.05
    assert len(series["/series/compute_time"][0]) == solved
    # the block's footprint at every step the stage logged, the plan at every successful
    # solve (a failed one, which a loaded machine can cause, has none to show)
    blocks = read_strips(saved, "/world/block")
    assert len(blocks) == steps and blocks.shape[1:] == (5, 2)
    plans = read_strips(saved, "/world/plan")
    assert len(plans) == solved - out.metrics["solve_failures"]
    assert plans.shape[1] == _condition().task.horizon.n + 1


@pytest.mark.slow  # real time or a long run: make test-slow
def test_no_viewer_listening_holds_nothing_up(capsys):
    """Steps are queued, not logged, on the caller's thread: a burst far faster than the
    logger overflows the queue, and the overflow is dropped and counted, not waited for."""
    view = LiveView(f"rerun+http://127.0.0.1:{_free_port()}/proxy", "nobody", 0.1)
    row = {"t": 0.0, "phase": "track", "x": np.zeros(4), "x_ref": np.zeros(4),
           "pusher_xy": np.zeros(2), "compute_s": 0.005, "age_s": 0.03, "solved": True}
    burst = 4 * QUEUE_STEPS
    for k in range(burst):
        view.step(dict(row, t=1.7e9 + 0.033 * k), np.zeros((4, 36)))
    assert 0 < view.dropped < burst
    view.close()  # bounded: it gives up on the unreachable viewer, and says so
    err = capsys.readouterr().err
    assert "live view:" in err and f"{view.dropped} steps dropped" in err
