"""Screenshots of each recording kind's default layout in the Rerun web viewer
(`make screenshots`, into docs/screenshots/).

Each shot runs one trial of a shipped experiment (`pipeline run --trial`, under
results/screenshots/), serves its recording with `rerun --serve-web` and photographs the
web viewer with headless Chromium (shoot.js; puppeteer-core and @sparticuz/chromium at the
versions of package-lock.json, the WebGL renderer). Usage: python tools/screenshots/take.py
[SHOT ...] (default: every shot).
"""
from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
import urllib.parse
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
RERUN = Path(sys.executable).with_name("rerun")

# shot -> (experiment, condition, trial): a Table 1 plan that fails its checks, one that
# passes, a Fig. 3 episode and a hardware trial against the simulated rig
SHOTS = {
    "table1_activation_failed": ("table1_contact_activation", "ipopt_with_ca", 0),
    "table1_friction": ("table1_friction", "ipopt_stc", 0),
    "fig3_eight": ("fig3_eight", "nlp_stc_rti", 0),
    "hw_circle": ("hw_circle", "nlp_stc_rti", 0),
}


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(port: int, timeout_s: float = 60.0) -> None:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.2)
    raise TimeoutError(f"nothing listens on port {port} after {timeout_s} s")


def recording(shot: str) -> Path:
    """Run the shot's trial (cached when it exists) and return its recording."""
    experiment, condition, trial = SHOTS[shot]
    out = ROOT / "results" / "screenshots"
    subprocess.run([sys.executable, "-m", "pipeline", "run", f"experiments/{experiment}.yaml",
                    "--only", condition, "--trial", str(trial), "--out", str(out)],
                   cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
    return out / experiment / f"{condition}__trial{trial:04d}.rrd"


def photograph(rrd: Path, png: Path) -> None:
    web, grpc = free_port(), free_port()
    # its own process group: `rerun` is a wrapper that starts the viewer's binary as a child,
    # and terminating the wrapper alone left the binary serving (and spinning) after the shot
    server = subprocess.Popen([str(RERUN), "--serve-web", "--web-viewer-port", str(web),
                               "--port", str(grpc), str(rrd)], start_new_session=True,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        wait_for(web)
        wait_for(grpc)
        source = urllib.parse.quote(f"rerun+http://127.0.0.1:{grpc}/proxy", safe="")
        url = f"http://127.0.0.1:{web}/?url={source}&renderer=webgl"
        subprocess.run(["node", str(HERE / "shoot.js"), url, str(png)], check=True)
    finally:
        os.killpg(server.pid, signal.SIGTERM)
        server.wait(timeout=10)


def main(shots: list[str]) -> int:
    unknown = [s for s in shots if s not in SHOTS]
    if unknown:
        print(f"unknown shot {', '.join(unknown)}; shots: {', '.join(SHOTS)}", file=sys.stderr)
        return 2
    folder = ROOT / "docs" / "screenshots"
    folder.mkdir(parents=True, exist_ok=True)
    for shot in shots or list(SHOTS):
        photograph(recording(shot), folder / f"{shot}.png")
        print(f"written: docs/screenshots/{shot}.png")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
